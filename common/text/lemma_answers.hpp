#pragma once
// The Lemmatizer's answers kept on disk, so a process does not ask WordNet again what an
// earlier one on the host already asked: WordNet binary-searches its exception lists with
// fseek + getc on streams the library keeps to itself, so every new word costs dozens of
// system calls (a quarter of an in-process val-seen run's CPU went there).
//
//   <dir>/<key>.lemmas   key: a hash of the answers' format and the dictionary files' names,
//                        sizes and modification times (a new WordNet is another file)
//
// Text, one answer a line after the header "travel-lemmas <key>":
//   s <word> <noun verb adjective adverb as 0/1> <noun lemma> <verb lemma>   (senses)
//   n <word> <noun lemma>                                                    (noun_lemma)
// fields separated by tabs. A file that does not parse in full is not used.
#include <filesystem>
#include <string>
#include <unordered_map>

#include "common/text/lemmatizer.hpp"

namespace travel::text {

struct LemmaAnswers {
  std::unordered_map<std::string, WordSenses> senses;
  std::unordered_map<std::string, std::string> noun_lemmas;
  size_t size() const { return senses.size() + noun_lemmas.size(); }
};

// The key of the dictionary at `dictionary_dir` (its index and exception files).
std::string lemma_answers_key(const std::filesystem::path& dictionary_dir);
std::filesystem::path lemma_answers_file(const std::filesystem::path& dir, const std::string& key);

// Adds the answers stored under `key` that `into` lacks; false (nothing added) when the file is
// missing, of another key or damaged.
bool read_lemma_answers(const std::filesystem::path& file, const std::string& key, LemmaAnswers& into);
// Stores them (store_cache_file); answers with a tab or newline in a field are left out.
void write_lemma_answers(const std::filesystem::path& file, const std::string& key, const LemmaAnswers& answers);

}  // namespace travel::text
