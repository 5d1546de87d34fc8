#include "common/text/lemmatizer.hpp"

#include <sys/mman.h>
#include <sys/stat.h>
#include <wn.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <unordered_set>
#include <vector>

#include "common/core/error.hpp"
#include "common/text/lemma_answers.hpp"

namespace travel::text {

namespace {

// WordNet takes mutable C strings and may write into them.
std::vector<char> c_string(const std::string& s) { return std::vector<char>(s.c_str(), s.c_str() + s.size() + 1); }

std::string base_form(const std::string& word, int pos) {
  auto buffer = c_string(word);
  const char* base = morphstr(buffer.data(), pos);
  return base ? std::string(base) : word;  // copy at once: morphstr's buffer is reused
}

// Only these can be inflected nouns (WordNet's noun detachment rules all remove an "s" or turn
// "men" into "man"; the irregular plurals that matter indoors are listed), so nothing else needs
// the slow, file-seeking WordNet look-up.
bool may_be_plural(std::string_view w) {
  static const std::unordered_set<std::string_view> kIrregular = {"feet", "teeth", "geese", "mice", "children",
                                                                  "people", "lice", "dice", "oxen", "knives"};
  return w.ends_with('s') || w.ends_with("men") || w.ends_with("ae") || w.ends_with("ia") || kIrregular.count(w);
}

// The singular of a possible plural, the word itself otherwise.
std::string cheap_noun_lemma(const std::string& word) {
  return word.size() > 64 || !may_be_plural(word) ? word : base_form(word, NOUN);
}

// WordNet binary-searches its index files and reads its data files with fseek + getc, so every
// look-up of a new word costs dozens of system calls (a quarter of the CPU samples of an
// in-process val-seen run once went there). Its index and data streams (28 MB in all) are
// replaced by memory streams over read-only mappings of the same files: the same answers, no
// system calls, and the pages shared by every process on the host.
void keep_dictionary_files_in_memory(FILE** streams) {
  for (int pos = 1; pos <= NUMPARTS; ++pos) {
    FILE* file = streams[pos];
    if (!file) continue;
    struct stat st {};
    if (::fstat(::fileno(file), &st) != 0 || st.st_size <= 0) continue;
    const auto size = static_cast<size_t>(st.st_size);
    void* bytes = ::mmap(nullptr, size, PROT_READ, MAP_SHARED, ::fileno(file), 0);
    if (bytes == MAP_FAILED) continue;
    // fmemopen does not write to a buffer opened "r"; the mapping stays for the process's life.
    FILE* memory = ::fmemopen(bytes, size, "r");
    if (!memory) {
      ::munmap(bytes, size);
      continue;
    }
    std::fclose(file);
    streams[pos] = memory;
  }
}

std::mutex& wordnet_mutex() {
  static std::mutex mutex;
  return mutex;
}

// Opens the dictionary once per process; the directory it was opened from.
const std::filesystem::path& open_wordnet() {
  static std::once_flag opened;
  static std::filesystem::path dir;
  std::call_once(opened, [] {
    const char* env = std::getenv("WNSEARCHDIR");
    const std::string searched = env ? env : DEFAULTPATH;
    if (wninit() != 0)
      throw Error("cannot open the WordNet 3.0 dictionary at " + searched +
                  "; install the Debian package wordnet-base or set WNSEARCHDIR to its dict directory");
    keep_dictionary_files_in_memory(indexfps);
    keep_dictionary_files_in_memory(datafps);
    dir = searched;
  });
  return dir;
}

}  // namespace

Lemmatizer& Lemmatizer::instance() {
  static Lemmatizer lemmatizer({});
  return lemmatizer;
}

Lemmatizer::Lemmatizer(const std::filesystem::path& answers_dir) {
  {
    std::lock_guard lock(wordnet_mutex());
    open_wordnet();
  }
  keep_answers_in(answers_dir);
}

void Lemmatizer::keep_answers_in(const std::filesystem::path& answers_dir) {
  std::lock_guard lock(wordnet_mutex());
  const std::string key = answers_dir.empty() ? "" : lemma_answers_key(open_wordnet());
  const std::filesystem::path file = answers_dir.empty() ? "" : lemma_answers_file(answers_dir, key);
  if (file == answers_file_) return;
  save_answers_locked();
  answers_key_ = key;
  answers_file_ = file;
  LemmaAnswers stored;
  if (!file.empty() && read_lemma_answers(file, key, stored)) {
    senses_.merge(stored.senses);
    noun_lemmas_.merge(stored.noun_lemmas);
  }
}

Lemmatizer::~Lemmatizer() {
  try {
    save_answers();
  } catch (...) {
    // a cache that cannot be saved is only asked again next time
  }
}

void Lemmatizer::save_answers() {
  std::lock_guard lock(wordnet_mutex());
  save_answers_locked();
}

void Lemmatizer::save_answers_locked() {
  if (answers_file_.empty() || unsaved_ == 0) return;
  LemmaAnswers all{senses_, noun_lemmas_};
  read_lemma_answers(answers_file_, answers_key_, all);  // what others stored meanwhile
  write_lemma_answers(answers_file_, answers_key_, all);
  unsaved_ = 0;
}

void Lemmatizer::answered() {
  if (++unsaved_ >= kSaveEvery) save_answers_locked();
}

WordSenses Lemmatizer::look_up(const std::string& word) {
  WordSenses s;
  if (word.empty() || word.size() > 64) {
    s.noun_lemma = s.verb_lemma = word;
    return s;
  }
  auto buffer = c_string(word);
  const unsigned int direct = in_wn(buffer.data(), ALL_POS);
  // WordNet's base form decides whether the word is a noun at all ("graffiti" -> "graffito"),
  // but the lemma itself is noun_lemma()'s, so every caller gets the same lemma for a word
  // whatever was looked up before.
  const std::string wordnet_noun = base_form(word, NOUN);
  s.noun_lemma = cheap_noun_lemma(word);
  s.verb_lemma = base_form(word, VERB);
  auto listed = [&](int pos, const std::string& lemma) {
    if (direct & bit(pos)) return true;
    if (lemma == word) return false;
    auto b = c_string(lemma);
    return (in_wn(b.data(), pos) & bit(pos)) != 0;
  };
  s.noun = listed(NOUN, wordnet_noun);
  s.verb = listed(VERB, s.verb_lemma);
  s.adjective = (direct & (bit(ADJ) | bit(ADJSAT))) != 0 || listed(ADJ, base_form(word, ADJ));
  s.adverb = (direct & bit(ADV)) != 0;
  if (!s.noun) s.noun_lemma = word;
  if (!s.verb) s.verb_lemma = word;
  return s;
}

WordSenses Lemmatizer::senses(std::string_view word) {
  std::lock_guard lock(wordnet_mutex());
  auto it = senses_.find(std::string(word));
  if (it == senses_.end()) {
    std::string key(word);
    it = senses_.emplace(key, look_up(key)).first;
    answered();
  }
  return it->second;
}

std::string Lemmatizer::noun_lemma(std::string_view word) {
  std::lock_guard lock(wordnet_mutex());
  std::string key(word);
  auto it = noun_lemmas_.find(key);
  if (it == noun_lemmas_.end()) {
    it = noun_lemmas_.emplace(key, cheap_noun_lemma(key)).first;
    answered();
  }
  return it->second;
}

}  // namespace travel::text
