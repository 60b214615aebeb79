#include "scene/json_reader.h"

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string_view>

#include "core/diagnostics.h"

namespace facet {
namespace {

// An input iterator over the text that counts the newlines nlohmann's lexer has consumed.
class LineCountingIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  struct Cursor {
    int line = 1;
    char last = 0;  // the character consumed last
  };

  LineCountingIterator(const char* p, Cursor* cursor) : p_(p), cursor_(cursor) {}
  reference operator*() const { return *p_; }
  LineCountingIterator& operator++() {
    cursor_->last = *p_;
    if (*p_ == '\n') ++cursor_->line;
    ++p_;
    return *this;
  }
  LineCountingIterator operator++(int) {
    LineCountingIterator old = *this;
    ++*this;
    return old;
  }
  bool operator==(const LineCountingIterator& other) const { return p_ == other.p_; }
  bool operator!=(const LineCountingIterator& other) const { return p_ != other.p_; }

 private:
  const char* p_;
  Cursor* cursor_;
};

// The names of one object's members, as an open-addressed table of (hash, member index) pairs:
// 8 bytes a key and no allocation per key, so that a check of n keys is O(n) in cache misses as
// well as in steps (a node-based std::unordered_set of 1.6 M strings was a third of the parse).
class MemberNameSet {
 public:
  void clear() {
    slots_.clear();
    count_ = 0;
  }
  bool empty() const { return count_ == 0; }
  // Adds members[index]'s name unless an earlier member has it; `name` is that name, given
  // before the member itself is appended.
  bool insert(std::string_view name, uint32_t index, const std::vector<JsonMember>& members) {
    if ((count_ + 1) * 2 > slots_.size()) grow();
    const uint32_t hash = hash_of(name);
    for (size_t at = hash & (slots_.size() - 1);; at = (at + 1) & (slots_.size() - 1)) {
      Slot& slot = slots_[at];
      if (slot.index_plus_one == 0) {
        slot = {hash, index + 1};
        ++count_;
        return true;
      }
      if (slot.hash == hash && members[slot.index_plus_one - 1].first == name) return false;
    }
  }

 private:
  struct Slot {
    uint32_t hash = 0;
    uint32_t index_plus_one = 0;  // 0: empty
  };
  static uint32_t hash_of(std::string_view name) {
    const uint64_t hash = std::hash<std::string_view>{}(name);
    return uint32_t(hash ^ (hash >> 32));
  }
  // Doubles the table (at most half full, so probes stay short) and re-places every slot by
  // its stored hash.
  void grow() {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(std::max<size_t>(64, old.size() * 2), Slot{});
    for (const Slot& slot : old) {
      if (slot.index_plus_one == 0) continue;
      size_t at = slot.hash & (slots_.size() - 1);
      while (slots_[at].index_plus_one != 0) at = (at + 1) & (slots_.size() - 1);
      slots_[at] = slot;
    }
  }

  std::vector<Slot> slots_;  // a power of two long
  size_t count_ = 0;
};

// Builds the JsonNode tree from nlohmann's SAX events.
class TreeBuilder : public nlohmann::json_sax<nlohmann::json> {
 public:
  TreeBuilder(const std::string& text, const std::string& file,
              LineCountingIterator::Cursor* cursor, uint64_t max_values)
      : text_(text), file_(file), cursor_(cursor), max_values_(max_values) {}

  JsonNode root;

  bool null() override { return add(JsonNode{}, cursor_->line); }
  bool boolean(bool value) override {
    JsonNode node;
    node.kind = JsonNode::Kind::kBool;
    node.boolean = value;
    return add(std::move(node), cursor_->line);
  }
  bool number_integer(number_integer_t value) override { return number(double(value)); }
  bool number_unsigned(number_unsigned_t value) override { return number(double(value)); }
  bool number_float(number_float_t value, const string_t&) override { return number(value); }
  bool string(string_t& value) override {
    JsonNode node;
    node.kind = JsonNode::Kind::kString;
    node.string = value;
    return add(std::move(node), cursor_->line);
  }
  bool binary(binary_t&) override { return false; }
  bool start_object(std::size_t) override { return open(JsonNode::Kind::kObject); }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(JsonNode::Kind::kArray); }
  bool end_array() override { return close(); }
  bool key(string_t& value) override {
    if (!is_new_key(value))
      throw InputError(file_, cursor_->line, "duplicate key \"" + value + "\"");
    pending_key_ = value;
    pending_key_line_ = cursor_->line;
    return true;
  }
  bool parse_error(std::size_t position, const std::string&,
                   const nlohmann::detail::exception& error) override {
    int line = 1;
    for (std::size_t i = 0; i + 1 < position && i < text_.size(); ++i) line += text_[i] == '\n';
    std::string message = error.what();
    // nlohmann's text starts "[json.exception.parse_error.101] parse error at line..."; keep the
    // part after its own location, which says what was wrong.
    if (auto colon = message.find(": "); colon != std::string::npos) message.erase(0, colon + 2);
    throw InputError(file_, line, "invalid JSON: " + message);
  }

 private:
  bool number(double value) {
    JsonNode node;
    node.kind = JsonNode::Kind::kNumber;
    node.number = value;
    // The lexer reads one character past a number before it reports it.
    return add(std::move(node), cursor_->line - (cursor_->last == '\n' ? 1 : 0));
  }
  bool open(JsonNode::Kind kind) {
    if (int(stack_.size()) >= kMaxJsonDepth)
      throw LimitError(file_, cursor_->line,
                       "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    JsonNode node;
    node.kind = kind;
    JsonNode* placed = place(std::move(node), cursor_->line);
    stack_.push_back(placed);
    return true;
  }
  bool close() {
    if (stack_.size() <= key_sets_.size()) key_sets_[stack_.size() - 1].clear();
    stack_.pop_back();
    return true;
  }
  // Whether the innermost open object has no member `key` yet: a scan of its members while it
  // has few, then a set of their names (one per nesting depth, reused), so that an object of n
  // keys is read in O(n), not O(n²).
  bool is_new_key(const std::string& key) {
    constexpr size_t kScannedMembers = 16;
    const std::vector<JsonMember>& members = stack_.back()->members;
    if (members.size() < kScannedMembers) {
      for (const auto& member : members)
        if (member.first == key) return false;
      return true;
    }
    const size_t depth = stack_.size() - 1;
    if (key_sets_.size() <= depth) key_sets_.resize(depth + 1);
    MemberNameSet& names = key_sets_[depth];
    if (names.empty())
      for (uint32_t i = 0; i < members.size(); ++i) names.insert(members[i].first, i, members);
    return names.insert(key, uint32_t(members.size()), members);
  }
  bool add(JsonNode node, int line) {
    place(std::move(node), line);
    return true;
  }
  JsonNode* place(JsonNode node, int line) {
    if (++values_ > max_values_)
      throw LimitError(file_, line, "more than " + std::to_string(max_values_) + " JSON values");
    node.line = line;
    if (stack_.empty()) {
      root = std::move(node);
      return &root;
    }
    JsonNode* parent = stack_.back();
    if (parent->kind == JsonNode::Kind::kArray) {
      parent->items.push_back(std::move(node));
      return &parent->items.back();
    }
    node.line = pending_key_line_;  // a member is reported where its key is
    parent->members.emplace_back(pending_key_, std::move(node));
    return &parent->members.back().second;
  }

  const std::string& text_;
  const std::string& file_;
  LineCountingIterator::Cursor* cursor_;
  // Pointers into the tree stay valid: a container is only appended to while it is the
  // innermost open one, and its children's storage is not touched after they close.
  std::vector<JsonNode*> stack_;
  std::vector<MemberNameSet> key_sets_;  // is_new_key's, per depth
  uint64_t values_ = 0;
  uint64_t max_values_;
  std::string pending_key_;
  int pending_key_line_ = 0;
};

}  // namespace

const char* json_kind_name(JsonNode::Kind kind) {
  switch (kind) {
    case JsonNode::Kind::kNull:
      return "null";
    case JsonNode::Kind::kBool:
      return "a boolean";
    case JsonNode::Kind::kNumber:
      return "a number";
    case JsonNode::Kind::kString:
      return "a string";
    case JsonNode::Kind::kArray:
      return "an array";
    case JsonNode::Kind::kObject:
      return "an object";
  }
  return "?";
}

JsonNode parse_json(const std::string& text, const std::string& file, uint64_t max_values) {
  LineCountingIterator::Cursor cursor;
  TreeBuilder builder(text, file, &cursor, max_values);
  LineCountingIterator first(text.data(), &cursor), last(text.data() + text.size(), &cursor);
  nlohmann::json::sax_parse(first, last, &builder);
  return std::move(builder.root);
}

}  // namespace facet
