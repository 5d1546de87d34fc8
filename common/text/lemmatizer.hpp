#pragma once
// Part of speech and base forms of English words from WordNet 3.0 (libwordnet, the Debian
// wordnet-dev package; the dictionary from wordnet-base, /usr/share/wordnet or $WNSEARCHDIR).
// The WordNet C library keeps its state in static buffers, so every call into it goes through
// one process-wide mutex; answers are cached, making repeated look-ups cheap and thread-safe,
// and kept on disk for the next process (lemma_answers.hpp).
#include <filesystem>
#include <string>
#include <string_view>
#include <unordered_map>

namespace travel::text {

struct WordSenses {
  bool noun = false;
  bool verb = false;
  bool adjective = false;
  bool adverb = false;
  // Base forms; equal to the word itself where it already is one or WordNet has no such form.
  std::string noun_lemma;  // "stairs" -> "stair", "shelves" -> "shelf"
  std::string verb_lemma;  // "walking" -> "walk", "left" -> "leave"
  bool known() const { return noun || verb || adjective || adverb; }
};

class Lemmatizer {
 public:
  // The process-wide instance, its answers in memory until keep_answers_in(); the first call
  // opens the WordNet dictionary and throws travel::Error if it cannot be found.
  static Lemmatizer& instance();
  // From now on reads answers from and saves them to `answers_dir` (after saving what is
  // unsaved to the previous one); empty: kept in memory only.
  void keep_answers_in(const std::filesystem::path& answers_dir);
  // One whose answers are read from and saved to `answers_dir` (lemma_answers.hpp; empty: kept
  // in memory only). Every instance shares the one WordNet of the process.
  explicit Lemmatizer(const std::filesystem::path& answers_dir);
  ~Lemmatizer();  // saves the answers found since the last save
  Lemmatizer(const Lemmatizer&) = delete;
  Lemmatizer& operator=(const Lemmatizer&) = delete;

  // Senses of a lower-case word; inflected forms count ("hallways" is a noun).
  WordSenses senses(std::string_view word);
  // "sofas" -> "sofa"; words without a noun sense are returned unchanged. Cheaper than
  // senses(): one WordNet morphology look-up, cached on its own.
  std::string noun_lemma(std::string_view word);

  // Stores the answers found since the last save, with those other processes stored meanwhile;
  // also done every kSaveEvery new answers and at destruction.
  void save_answers();
  static constexpr size_t kSaveEvery = 1000;

 private:
  WordSenses look_up(const std::string& word);  // requires wordnet_mutex()
  void save_answers_locked();
  void answered();  // a new answer: counts it, saves when kSaveEvery are unsaved

  std::filesystem::path answers_file_;  // empty: not kept
  std::string answers_key_;
  size_t unsaved_ = 0;
  std::unordered_map<std::string, WordSenses> senses_;
  std::unordered_map<std::string, std::string> noun_lemmas_;
};

}  // namespace travel::text
