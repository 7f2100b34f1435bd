#pragma once
/// \file
/// Reading the committed libFuzzer dictionaries (fuzz/*.dict), for the tests that check every
/// registered name and key is a word of them.

#include <fstream>
#include <set>
#include <string>

#include <gtest/gtest.h>

namespace safetwist::testing {

/// The quoted entries of a libFuzzer dictionary ("WORD" per line; # comments).
inline std::set<std::string> dictionaryWords(const std::string& name) {
  std::ifstream in(std::string(SAFETWIST_SOURCE_DIR) + "/fuzz/" + name);
  EXPECT_TRUE(in) << name;
  std::set<std::string> words;
  for (std::string line; std::getline(in, line);) {
    if (line.size() >= 2 && line.front() == '"' && line.back() == '"') {
      words.insert(line.substr(1, line.size() - 2));
    }
  }
  return words;
}

}  // namespace safetwist::testing
