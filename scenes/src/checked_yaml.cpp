#include "checked_yaml.h"

#include <algorithm>
#include <charconv>
#include <cstdint>

#include "geoloc/scenes/scenario_loader.h"
#include "geoloc/util/text.h"

namespace geoloc::scenes::checked_yaml {
namespace {

using util::Trim;

// Strict UTF-8 (RFC 3629): no overlong forms, surrogates or code points past
// U+10FFFF. Outputs are JSON, which needs it; checked on load, not when the
// first output is written after the whole flight.
bool IsUtf8(const std::string& s) {
  size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    int extra = 0;
    std::uint32_t cp = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      extra = 1;
      cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      extra = 2;
      cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      extra = 3;
      cp = c & 0x07;
    } else {
      return false;
    }
    if (i + extra >= s.size()) return false;  // truncated sequence
    for (int k = 1; k <= extra; ++k) {
      const auto d = static_cast<unsigned char>(s[i + k]);
      if ((d & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (d & 0x3F);
    }
    static const std::uint32_t kMin[] = {0, 0x80, 0x800, 0x10000};
    if (cp < kMin[extra] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += extra + 1;
  }
  return true;
}

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      const size_t substitute = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      row[j] = std::min({above + 1, row[j - 1] + 1, substitute});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string Join(const std::vector<std::string>& items) {
  std::string joined;
  for (const std::string& item : items) {
    if (!joined.empty()) joined += ", ";
    joined += item;
  }
  return joined;
}

// " (did you mean 'x'?)" when one of `candidates` is a few edits from `word`.
std::string Suggestion(const std::string& word, const std::vector<std::string>& candidates) {
  const size_t allowed = word.size() <= 4 ? 1 : (word.size() <= 8 ? 2 : 3);
  const std::string* best = nullptr;
  size_t best_distance = allowed + 1;
  for (const std::string& c : candidates) {
    const size_t d = EditDistance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = &c;
    }
  }
  return best ? " (did you mean '" + *best + "'?)" : "";
}

std::string Describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Sequence:
      return "a list";
    default:
      return "an empty value";
  }
}

std::string Context::Where(const std::string& dotted_path, const YAML::Mark& mark) const {
  std::string prefix = dotted_path;
  while (!prefix.empty()) {
    const auto it = created_.find(prefix);
    if (it != created_.end()) return "--set " + it->second;
    const auto dot = prefix.rfind('.');
    if (dot == std::string::npos) break;
    prefix.resize(dot);
  }
  if (mark.line < 0) return source_;
  return source_ + ":" + std::to_string(mark.line + 1) +
         (columns_ ? ":" + std::to_string(mark.column + 1) : "");
}

void Context::RecordKeys(const std::string& dotted_path,
                         const std::vector<std::string>& known) const {
  if (!keys_) return;
  std::string block;
  for (size_t i = 0; i < dotted_path.size(); ++i) {
    block += dotted_path[i];
    if (dotted_path[i] == '[') {
      while (i + 1 < dotted_path.size() && dotted_path[i + 1] != ']') ++i;
    }
  }
  (*keys_)[block] = known;
}

void Context::Fail(const std::string& dotted_path, const YAML::Mark& mark,
                   const std::string& message) const {
  throw ScenarioError(Where(dotted_path, mark) + ": " + message);
}

Block::Block(const Context& ctx, const YAML::Node& node, std::string path, YAML::Mark mark,
             std::vector<std::string> known)
    : ctx_(ctx), path_(std::move(path)), mark_(mark), known_(std::move(known)) {
  ctx_.RecordKeys(path_, known_);
  if (!node.IsMap()) {
    ctx_.Fail(path_, mark_,
              (path_.empty() ? "the document" : path_) + ": expected a map of keys, got " +
                  Describe(node));
  }
  for (const auto& kv : node) {
    const YAML::Mark key_mark = kv.first.Mark();
    if (!kv.first.IsScalar()) {
      ctx_.Fail(path_, key_mark, "keys " + Where() + " must be plain names");
    }
    const std::string key = kv.first.Scalar();
    if (std::find(known_.begin(), known_.end(), key) == known_.end()) {
      ctx_.Fail(PathOf(key), key_mark,
                "unknown key '" + key + "' " + Where() + " (known: " + Join(known_) + ")" +
                    Suggestion(key, known_));
    }
    const auto [it, inserted] = entries_.emplace(key, Entry{key_mark, kv.second});
    if (!inserted) {
      ctx_.Fail(PathOf(key), key_mark,
                "duplicate key '" + key + "' " + Where() + " (first at line " +
                    std::to_string(it->second.mark.line + 1) + ")");
    }
  }
}

void Block::Require(const std::string& key, const std::string& why) const {
  if (!Has(key)) {
    ctx_.Fail(path_, mark_, "missing required key '" + key + "' " + Where() + why);
  }
}

void Block::Fail(const std::string& key, const std::string& message) const {
  const auto it = entries_.find(key);
  ctx_.Fail(PathOf(key), it == entries_.end() ? mark_ : it->second.mark, message);
}

std::string Block::WhereIs(const std::string& key) const {
  const auto it = entries_.find(key);
  return ctx_.Where(PathOf(key), it == entries_.end() ? mark_ : it->second.mark);
}

void Block::String(const std::string& key, std::string* out) const {
  const YAML::Node* value = Find(key);
  if (!value) return;
  if (!value->IsScalar()) Fail(key, PathOf(key) + ": expected a string, got " + Describe(*value));
  if (!IsUtf8(value->Scalar())) {
    Fail(key, PathOf(key) + ": is not valid UTF-8 text; save the file as UTF-8");
  }
  *out = value->Scalar();
}

void Block::Double(const std::string& key, double* out) const {
  const YAML::Node* value = Find(key);
  if (!value) return;
  if (value->IsScalar()) {
    try {
      *out = value->as<double>();
      return;
    } catch (const YAML::Exception&) {
    }
  }
  Fail(key, PathOf(key) + ": expected a number, got " + Describe(*value));
}

void Block::Int(const std::string& key, int* out) const {
  const YAML::Node* value = Find(key);
  if (!value) return;
  if (value->IsScalar()) {
    std::string text = value->Scalar();
    if (!text.empty() && text[0] == '+') text.erase(0, 1);
    int parsed = 0;
    const char* end = text.data() + text.size();
    const auto result = std::from_chars(text.data(), end, parsed, 10);
    if (!text.empty() && result.ec == std::errc() && result.ptr == end) {
      *out = parsed;
      return;
    }
  }
  Fail(key, PathOf(key) + ": expected an integer, got " + Describe(*value));
}

void Block::Bool(const std::string& key, bool* out) const {
  const YAML::Node* value = Find(key);
  if (!value) return;
  if (value->IsScalar()) {
    const std::string& text = value->Scalar();
    if (text == "true" || text == "false") {
      *out = text == "true";
      return;
    }
  }
  Fail(key, PathOf(key) + ": expected true or false, got " + Describe(*value));
}

void Block::UInt64(const std::string& key, std::uint64_t* out) const {
  const YAML::Node* value = Find(key);
  if (!value) return;
  if (value->IsScalar()) {
    const std::string& text = value->Scalar();
    std::uint64_t parsed = 0;
    const char* end = text.data() + text.size();
    const auto result = std::from_chars(text.data(), end, parsed, 10);
    if (!text.empty() && result.ec == std::errc() && result.ptr == end) {
      *out = parsed;
      return;
    }
  }
  Fail(key, PathOf(key) + ": expected a non-negative integer, got " + Describe(*value));
}

void Block::NameList(const std::string& key, const std::vector<std::string>& allowed,
                     std::vector<std::string>* out) const {
  const YAML::Node* value = Find(key);
  if (!value) return;
  if (!value->IsSequence()) {
    Fail(key, PathOf(key) + ": expected a list such as [" + Join(allowed) + "], got " +
                  Describe(*value));
  }
  std::vector<std::string> names;
  for (size_t i = 0; i < value->size(); ++i) {
    const YAML::Node item = (*value)[i];
    const std::string item_path = PathOf(key) + "[" + std::to_string(i) + "]";
    if (!item.IsScalar() ||
        std::find(allowed.begin(), allowed.end(), item.Scalar()) == allowed.end()) {
      Fail(key, item_path + ": unknown value " + Describe(item) + " (allowed: " + Join(allowed) +
                    ")" + (item.IsScalar() ? Suggestion(item.Scalar(), allowed) : ""));
    }
    if (std::find(names.begin(), names.end(), item.Scalar()) != names.end()) {
      Fail(key, item_path + ": '" + item.Scalar() + "' is listed twice");
    }
    names.push_back(item.Scalar());
  }
  if (names.empty()) Fail(key, PathOf(key) + ": the list is empty; name at least one");
  *out = names;
}

void Block::MaxItems(const std::string& key, size_t max) const {
  const YAML::Node* value = Find(key);
  if (value && value->IsSequence() && value->size() > max) {
    Fail(key, PathOf(key) + ": " + std::to_string(value->size()) + " items, over the limit of " +
                  std::to_string(max));
  }
}

std::vector<Block> Block::Items(const std::string& key,
                                const std::vector<std::string>& known) const {
  std::vector<Block> items;
  const auto it = entries_.find(key);
  if (it == entries_.end()) return items;
  const YAML::Node& list = it->second.value;
  if (!list.IsSequence()) {
    Fail(key, PathOf(key) + ": expected a list of maps, got " + Describe(list));
  }
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node item = list[i];
    const YAML::Mark mark = item.Mark().line < 0 ? it->second.mark : item.Mark();
    items.emplace_back(ctx_, item, PathOf(key) + "[" + std::to_string(i) + "]", mark, known);
  }
  return items;
}

Block Block::Child(const std::string& key, std::vector<std::string> known) const {
  const auto it = entries_.find(key);
  return Block(ctx_, it->second.value, PathOf(key), it->second.mark, std::move(known));
}

YAML::Node ParseDocument(const std::string& yaml_text, const std::string& source_name) {
  try {
    return YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    const int line = e.mark.line < 0 ? 0 : e.mark.line;
    throw ScenarioError(source_name + ":" + std::to_string(line + 1) + ": YAML syntax error: " +
                        e.msg + " (column " + std::to_string(e.mark.column + 1) + ")");
  }
}

namespace {

// One component of an override path: a key, then any list indices
// ("tags[1]" is the key "tags" and the index 1).
struct PathPart {
  std::string key;
  std::vector<size_t> indices;
};

// Splits "world.tags[1].size_m" into its parts; throws naming the override
// when a key is empty or an index is not a non-negative integer in [...].
std::vector<PathPart> SplitPath(const std::string& path, const std::string& where) {
  std::vector<PathPart> parts;
  std::string::size_type start = 0;
  while (true) {
    const auto dot = path.find('.', start);
    const std::string text = Trim(path.substr(start, dot == std::string::npos ? dot : dot - start));
    PathPart part;
    const auto bracket = text.find('[');
    part.key = Trim(text.substr(0, bracket));
    if (part.key.empty()) {
      throw ScenarioError(where + ": malformed override; empty key in the path '" + path + "'");
    }
    auto pos = bracket;
    while (pos != std::string::npos && pos < text.size()) {
      const auto close = text.find(']', pos);
      const std::string digits =
          close == std::string::npos ? "" : Trim(text.substr(pos + 1, close - pos - 1));
      size_t index = 0;
      const char* end = digits.data() + digits.size();
      const auto parsed = std::from_chars(digits.data(), end, index, 10);
      if (text[pos] != '[' || digits.empty() || parsed.ec != std::errc() || parsed.ptr != end) {
        throw ScenarioError(where + ": malformed override; '" + text +
                            "' in the path: a list index is written [N] with N a "
                            "non-negative integer, as in world.tags[1].size_m");
      }
      part.indices.push_back(index);
      pos = close + 1;
    }
    parts.push_back(part);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

// The item `index` of the list `list` (at `dotted`); throws naming the
// override when `list` is not a list or the index is past its end.
YAML::Node ListItem(const YAML::Node& list, size_t index, const std::string& dotted,
                    const std::string& where) {
  if (!list.IsDefined() || list.IsNull()) {
    throw ScenarioError(where + ": '" + dotted + "' is not in the scenario, so it has no item [" +
                        std::to_string(index) +
                        "]; an index addresses an item of an existing list");
  }
  if (!list.IsSequence()) {
    throw ScenarioError(where + ": '" + dotted + "' holds " + Describe(list) +
                        ", not a list, so it has no item [" + std::to_string(index) + "]");
  }
  if (index >= list.size()) {
    throw ScenarioError(
        where + ": index " + std::to_string(index) + " is out of range: '" + dotted + "' has " +
        std::to_string(list.size()) + " item(s)" +
        (list.size() > 0 ? " (indices 0 to " + std::to_string(list.size() - 1) + ")" : "") +
        "; an override replaces an item, it does not add one");
  }
  // A const lookup: a non-const operator[] would turn the list into a map.
  const YAML::Node& items = list;
  return items[index];
}

}  // namespace

void ApplyOverride(const std::string& text, YAML::Node* root, Context* ctx) {
  const std::string where = "--set " + text;
  const auto eq = text.find('=');
  if (eq == std::string::npos) {
    throw ScenarioError(where + ": malformed override; expected path.to.key=value");
  }
  const std::string path = Trim(text.substr(0, eq));
  if (path.empty()) {
    throw ScenarioError(where + ": malformed override; the key path before '=' is empty");
  }
  const std::vector<PathPart> parts = SplitPath(path, where);

  YAML::Node value;
  try {
    value = YAML::Load(text.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ScenarioError(where + ": cannot read the value as YAML: " + e.msg);
  }

  if (!root->IsMap()) {
    if (root->IsDefined() && !root->IsNull()) {
      throw ScenarioError(where + ": the document is not a map of keys");
    }
    root->reset(YAML::Node(YAML::NodeType::Map));
  }
  // reset() rebinds a handle; operator= on a Node would overwrite the node
  // it refers to (yaml-cpp reference semantics). `node` is always a map.
  YAML::Node node;
  node.reset(*root);
  std::string dotted;
  for (size_t i = 0; i < parts.size(); ++i) {
    const PathPart& part = parts[i];
    const bool last = i + 1 == parts.size();
    dotted += (i == 0 ? "" : ".") + part.key;
    if (last && part.indices.empty()) break;  // a key of the map `node`: set below
    YAML::Node child = node[part.key];
    for (size_t k = 0; k < part.indices.size(); ++k) {
      YAML::Node item = ListItem(child, part.indices[k], dotted, where);
      dotted += "[" + std::to_string(part.indices[k]) + "]";
      child.reset(item);
    }
    if (last) {  // a list item: replace it
      child = value;
      ctx->RecordOverride(dotted, text);
      return;
    }
    if (!child.IsDefined() || child.IsNull()) {
      if (!part.indices.empty()) {
        throw ScenarioError(where + ": '" + dotted + "' is empty, not a map of keys");
      }
      if (!child.IsDefined()) ctx->RecordOverride(dotted, text);
      child = YAML::Node(YAML::NodeType::Map);
    } else if (!child.IsMap()) {
      throw ScenarioError(where + ": '" + dotted + "' holds " + Describe(child) +
                          ", not a map of keys");
    }
    node.reset(child);
  }
  YAML::Node leaf = node[parts.back().key];
  leaf = value;
  ctx->RecordOverride(dotted, text);
}

}  // namespace geoloc::scenes::checked_yaml
