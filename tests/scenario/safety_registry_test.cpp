// The registry of safety stages (registry/builtin.hpp) is what the loader and the fuzzers
// know: every stage's method, preset names, keys and choice words are words of the fuzz
// dictionaries, so that a new stage cannot be left out of the fuzzing unnoticed.

#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "safetwist/registry/builtin.hpp"

#include "support/fuzz_dictionary.hpp"

namespace safetwist {
namespace {

using testing::dictionaryWords;

TEST(SafetyStageRegistry, EveryWordOfEveryStageIsInTheFuzzDictionaries) {
  const std::set<std::string> loader = dictionaryWords("scenario_loader.dict");
  const std::set<std::string> set_override = dictionaryWords("set_override.dict");
  for (const safety::SafetyStageEntry& stage : registry::safetyStages().entries()) {
    std::vector<std::string> words = {stage.name};
    for (const safety::StagePreset& preset : stage.presets) words.push_back(preset.name);
    for (const ParameterSpec& spec : stage.schema.specs()) {
      words.push_back(spec.key);
      words.insert(words.end(), spec.choices.begin(), spec.choices.end());
    }
    for (const std::string& word : words) {
      EXPECT_TRUE(loader.contains(word + ": ")) << stage.name << ": '" << word << ": '";
      EXPECT_TRUE(set_override.contains(word + "=")) << stage.name << ": '" << word << "='";
      EXPECT_TRUE(set_override.contains(word + ".")) << stage.name << ": '" << word << ".'";
    }
  }
}

}  // namespace
}  // namespace safetwist
