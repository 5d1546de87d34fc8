#include "common/text/lemma_answers.hpp"

#include <sys/stat.h>

#include <string_view>
#include <vector>

#include "common/core/cache_file.hpp"
#include "common/core/stable_hash.hpp"

namespace travel::text {

namespace {

// Bump when Lemmatizer::look_up or noun_lemma answer differently.
constexpr std::string_view kFormat = "travel-lemmas 1";

bool plain(std::string_view field) { return field.find_first_of("\t\n") == std::string_view::npos; }

std::vector<std::string_view> fields_of(std::string_view line) {
  std::vector<std::string_view> out;
  while (true) {
    const size_t tab = line.find('\t');
    out.push_back(line.substr(0, tab));
    if (tab == std::string_view::npos) return out;
    line.remove_prefix(tab + 1);
  }
}

}  // namespace

std::string lemma_answers_key(const std::filesystem::path& dictionary_dir) {
  FastContentHasher hasher;
  hasher.add(kFormat);
  for (const char* name : {"index.noun", "index.verb", "index.adj", "index.adv", "noun.exc", "verb.exc", "adj.exc",
                           "adv.exc"}) {
    struct stat st {};
    const auto file = (dictionary_dir / name).string();
    const std::string identity =
        ::stat(file.c_str(), &st) != 0
            ? file + " absent"
            : file + " " + std::to_string(st.st_size) + " " + std::to_string(st.st_mtim.tv_sec) + "." +
                  std::to_string(st.st_mtim.tv_nsec);
    hasher.add(identity);
  }
  return hasher.hex();
}

std::filesystem::path lemma_answers_file(const std::filesystem::path& dir, const std::string& key) {
  return dir / (key + ".lemmas");
}

bool read_lemma_answers(const std::filesystem::path& file, const std::string& key, LemmaAnswers& into) {
  std::string text;
  if (!read_cache_file(file, text)) return false;
  std::string_view rest = text;
  const std::string header = "travel-lemmas " + key + "\n";
  if (!rest.starts_with(header)) return false;
  rest.remove_prefix(header.size());
  LemmaAnswers read;
  while (!rest.empty()) {
    const size_t end = rest.find('\n');
    if (end == std::string_view::npos) return false;  // torn
    const auto f = fields_of(rest.substr(0, end));
    rest.remove_prefix(end + 1);
    if (f[0] == "s" && f.size() == 5 && f[2].size() == 4 && f[2].find_first_not_of("01") == std::string_view::npos) {
      WordSenses s;
      s.noun = f[2][0] == '1';
      s.verb = f[2][1] == '1';
      s.adjective = f[2][2] == '1';
      s.adverb = f[2][3] == '1';
      s.noun_lemma = f[3];
      s.verb_lemma = f[4];
      read.senses.emplace(f[1], std::move(s));
    } else if (f[0] == "n" && f.size() == 3) {
      read.noun_lemmas.emplace(f[1], f[2]);
    } else {
      return false;
    }
  }
  into.senses.merge(read.senses);
  into.noun_lemmas.merge(read.noun_lemmas);
  return true;
}

void write_lemma_answers(const std::filesystem::path& file, const std::string& key, const LemmaAnswers& answers) {
  std::string out = "travel-lemmas " + key + "\n";
  for (const auto& [word, s] : answers.senses) {
    if (!plain(word) || !plain(s.noun_lemma) || !plain(s.verb_lemma)) continue;
    out += "s\t" + word + "\t";
    for (bool flag : {s.noun, s.verb, s.adjective, s.adverb}) out += flag ? '1' : '0';
    out += "\t" + s.noun_lemma + "\t" + s.verb_lemma + "\n";
  }
  for (const auto& [word, lemma] : answers.noun_lemmas)
    if (plain(word) && plain(lemma)) out += "n\t" + word + "\t" + lemma + "\n";
  store_cache_file(file, out, "lemma answers");
}

}  // namespace travel::text
