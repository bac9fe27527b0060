#pragma once
// The checked-YAML engine under the scenario format (private to
// geoloc_scenes): YAML maps read against the keys they may hold, typed and
// checked values, and errors that say where, "FILE:LINE: message" or
// "--set OVERRIDE: message", as ScenarioError. The format readers
// (scenario_loader.cpp) say which keys each block has; this says how any
// block is read.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "geoloc/scenes/enum_names.h"

namespace geoloc::scenes::checked_yaml {

// "a, b, c".
std::string Join(const std::vector<std::string>& items);

// A value as errors name it: 'text', a map, a list or an empty value.
std::string Describe(const YAML::Node& node);

// " (did you mean 'x'?)" when one of `candidates` is a few edits from `word`.
std::string Suggestion(const std::string& word, const std::vector<std::string>& candidates);

// Where errors point: the file and line, or the --set override that put the
// offending key or value into the tree.
class Context {
 public:
  // `columns`: places carry the column too, "FILE:LINE:COLUMN" (the dataset
  // manifest's errors); the scenario's name the line only.
  explicit Context(std::string source, bool columns = false)
      : source_(std::move(source)), columns_(columns) {}

  const std::string& source() const { return source_; }

  void RecordOverride(const std::string& dotted_path, const std::string& text) {
    created_[dotted_path] = text;
  }

  std::string Where(const std::string& dotted_path, const YAML::Mark& mark) const;

  // When set, every block made records the keys it may hold under its path,
  // list indices written [] ("world.tags[]"): what the format reads, for
  // the test that holds docs/scenario-format.md to it (ScenarioKeysRead).
  void RecordKeysInto(std::map<std::string, std::vector<std::string>>* keys) { keys_ = keys; }
  void RecordKeys(const std::string& dotted_path, const std::vector<std::string>& known) const;

  [[noreturn]] void Fail(const std::string& dotted_path, const YAML::Mark& mark,
                         const std::string& message) const;

 private:
  std::string source_;
  bool columns_ = false;
  std::map<std::string, std::string> created_;                       // dotted path -> override text
  std::map<std::string, std::vector<std::string>>* keys_ = nullptr;  // RecordKeysInto
};

// A key's allowed words (enum_names.h holds the format's tables).
template <typename E>
using EnumValues = NameTable<E>;

// One YAML map of the format, with the keys it may hold. Unknown and
// duplicate keys are rejected when it is made. A reader leaves `*out` as it
// is (the default) when the key is absent.
class Block {
 public:
  Block(const Context& ctx, const YAML::Node& node, std::string path, YAML::Mark mark,
        std::vector<std::string> known);

  bool Has(const std::string& key) const { return entries_.count(key) > 0; }

  std::string PathOf(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }

  void Require(const std::string& key, const std::string& why = "") const;

  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;

  // Where `key` is, as errors name it ("FILE:LINE[:COLUMN]" or "--set ..."),
  // for a check made after reading; the block's own place when it is absent.
  std::string WhereIs(const std::string& key) const;

  void String(const std::string& key, std::string* out) const;  // UTF-8 text
  void Double(const std::string& key, double* out) const;
  void Int(const std::string& key, int* out) const;
  void Bool(const std::string& key, bool* out) const;  // true or false only
  void UInt64(const std::string& key, std::uint64_t* out) const;

  // A list of names, each one of `allowed` and none twice.
  void NameList(const std::string& key, const std::vector<std::string>& allowed,
                std::vector<std::string>* out) const;

  // Fails when the list under `key` holds more than `max` items.
  void MaxItems(const std::string& key, size_t max) const;

  // The maps of a list value, each checked against `known`; paths key[i].
  std::vector<Block> Items(const std::string& key, const std::vector<std::string>& known) const;

  template <typename E>
  void Enum(const std::string& key, const EnumValues<E>& values, E* out) const {
    const YAML::Node* value = Find(key);
    if (!value) return;
    std::vector<std::string> names;
    for (const auto& [name, e] : values) {
      if (value->IsScalar() && value->Scalar() == name) {
        *out = e;
        return;
      }
      names.push_back(name);
    }
    const std::string hint = value->IsScalar() ? Suggestion(value->Scalar(), names) : "";
    Fail(key, PathOf(key) + ": unknown value " + Describe(*value) + " (allowed: " + Join(names) +
                  ")" + hint);
  }

  // The map under `key`, which must be present (Has or Require first).
  Block Child(const std::string& key, std::vector<std::string> known) const;

 private:
  struct Entry {
    YAML::Mark mark;
    YAML::Node value;
  };

  std::string Where() const { return path_.empty() ? "at top level" : "in '" + path_ + "'"; }

  const YAML::Node* Find(const std::string& key) const {
    const auto it = entries_.find(key);
    return it == entries_.end() ? nullptr : &it->second.value;
  }

  const Context& ctx_;
  std::string path_;
  YAML::Mark mark_;  // where the map's key is (the document start for the top level)
  std::vector<std::string> known_;
  std::map<std::string, Entry> entries_;
};

// The YAML tree of `yaml_text`; a syntax error names `source_name`, the line
// and the column.
YAML::Node ParseDocument(const std::string& yaml_text, const std::string& source_name);

// Puts "a.b.c=value" into the tree, making the maps on the way, and records
// in `ctx` what it made, so that errors there name the override.
void ApplyOverride(const std::string& text, YAML::Node* root, Context* ctx);

}  // namespace geoloc::scenes::checked_yaml
