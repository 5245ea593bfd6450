// The CDR walk: members in declaration order, each primitive aligned to its size from the first
// byte after the encapsulation header. Fast CDR 1.0 skips an alignment when the previous value
// was at least as large (Cdr::alignment compares with m_lastDataSize), but every value it
// writes leaves the position aligned to that value's size, so the skip never changes the
// layout: this plain-CDR walk reads what it writes (see tests/unit/idl/cdr_layout_test.cpp).

#include "maglev/idl/decoder.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstring>
#include <limits>
#include <utility>

#include "maglev/idl/error.hpp"
#include "type_facts.hpp"

namespace maglev::idl {

namespace {

constexpr std::size_t kHeaderSize = 4;
constexpr std::size_t kMaxTrailingPadding = 3;

std::string hex_byte(std::uint8_t byte) {
  static constexpr char kDigits[] = "0123456789abcdef";
  return std::string("0x") + kDigits[byte >> 4] + kDigits[byte & 0xF];
}

// Reads primitives from a sample, checking every length.
class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> sample) : data_(sample) {
    if (data_.size() < kHeaderSize) {
      throw CdrError(0, "a sample of " + std::to_string(data_.size()) +
                            " bytes is shorter than the 4-byte encapsulation header");
    }
    if (data_[0] != 0 || data_[1] > 1) {
      throw CdrError(0, "unsupported encapsulation " + hex_byte(data_[0]) + " " +
                            hex_byte(data_[1]) +
                            " (expected plain CDR: 0x00 0x01 little-endian or 0x00 0x00 "
                            "big-endian)");
    }
    const bool little_endian = data_[1] == 1;
    swap_ = little_endian != (std::endian::native == std::endian::little);
    position_ = kHeaderSize;
  }

  std::size_t position() const { return position_; }
  std::size_t remaining() const { return data_.size() - std::min(position_, data_.size()); }

  // Aligns to `size` and returns the `size` bytes there as an unsigned integer of that size.
  template <class Unsigned>
  Unsigned read(std::string_view what) {
    constexpr std::size_t size = sizeof(Unsigned);
    position_ = kHeaderSize + (position_ - kHeaderSize + size - 1) / size * size;
    require(size, what);
    Unsigned value = 0;
    std::memcpy(&value, data_.data() + position_, size);
    position_ += size;
    if (swap_ && size > 1) value = byte_swap(value);
    return value;
  }

  // `count` raw bytes (no alignment).
  std::span<const std::uint8_t> bytes(std::size_t count, std::string_view what) {
    require(count, what);
    const auto view = data_.subspan(position_, count);
    position_ += count;
    return view;
  }

  void require(std::size_t count, std::string_view what) const {
    if (remaining() < count) {
      throw CdrError(std::min(position_, data_.size()),
                     "need " + std::to_string(count) + " bytes for " + std::string(what) + ", " +
                         std::to_string(remaining()) + " left");
    }
  }

 private:
  template <class Unsigned>
  static Unsigned byte_swap(Unsigned value) {
    Unsigned swapped = 0;
    for (std::size_t i = 0; i < sizeof(Unsigned); ++i) {
      swapped = static_cast<Unsigned>((swapped << 8) | (value & 0xFF));
      value = static_cast<Unsigned>(value >> 8);
    }
    return swapped;
  }

  std::span<const std::uint8_t> data_;
  std::size_t position_ = 0;
  bool swap_ = false;
};

Value read_primitive(TypeKind kind, Reader& reader) {
  const std::string_view what = kind_name(kind);
  switch (kind) {
    case TypeKind::kBoolean: {
      const std::size_t at = reader.position();
      const auto byte = reader.read<std::uint8_t>(what);
      if (byte > 1) {
        throw CdrError(at, "boolean value " + std::to_string(byte) + " is not 0 or 1");
      }
      return byte == 1;
    }
    case TypeKind::kChar:
      return std::string(1, static_cast<char>(reader.read<std::uint8_t>(what)));
    case TypeKind::kOctet:
    case TypeKind::kUInt8:
      return std::uint64_t{reader.read<std::uint8_t>(what)};
    case TypeKind::kInt8:
      return std::int64_t{std::bit_cast<std::int8_t>(reader.read<std::uint8_t>(what))};
    case TypeKind::kInt16:
      return std::int64_t{std::bit_cast<std::int16_t>(reader.read<std::uint16_t>(what))};
    case TypeKind::kUInt16:
      return std::uint64_t{reader.read<std::uint16_t>(what)};
    case TypeKind::kInt32:
      return std::int64_t{std::bit_cast<std::int32_t>(reader.read<std::uint32_t>(what))};
    case TypeKind::kUInt32:
      return std::uint64_t{reader.read<std::uint32_t>(what)};
    case TypeKind::kInt64:
      return std::int64_t{std::bit_cast<std::int64_t>(reader.read<std::uint64_t>(what))};
    case TypeKind::kUInt64:
      return std::uint64_t{reader.read<std::uint64_t>(what)};
    case TypeKind::kFloat:
      return double{std::bit_cast<float>(reader.read<std::uint32_t>(what))};
    case TypeKind::kDouble:
      return std::bit_cast<double>(reader.read<std::uint64_t>(what));
    default:
      break;
  }
  throw CdrError(reader.position(), "internal error: not a primitive");
}

std::string read_string(Reader& reader) {
  const auto length = reader.read<std::uint32_t>("a string length");
  if (length == 0) return {};  // Fast CDR reads a zero length as ""; its writer never emits it
  const auto bytes = reader.bytes(length, "a string of " + std::to_string(length) + " bytes");
  if (bytes.back() != 0) {
    throw CdrError(reader.position() - 1,
                   "a string of length " + std::to_string(length) + " is not NUL-terminated");
  }
  return {bytes.begin(), bytes.end() - 1};
}

std::string read_enumerator(const EnumType& type, Reader& reader) {
  const std::size_t at = reader.position();
  const auto value = reader.read<std::uint32_t>("an enum");
  if (value >= type.enumerators.size()) {
    throw CdrError(
        at, "value " + std::to_string(value) + " of enum " + type.name + " has no enumerator");
  }
  return type.enumerators[value];
}

void append_json_string(std::string_view text, std::string& out) {
  out += '"';
  for (const char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          static constexpr char kDigits[] = "0123456789abcdef";
          out += "\\u00";
          out += kDigits[(c >> 4) & 0xF];
          out += kDigits[c & 0xF];
        } else {
          out += c;
        }
    }
  }
  out += '"';
}

// One sample's walk: the reader, the facts about its types, and the budget of text that the
// sequences may render. A sequence count is checked against the bytes left, but elements that
// take no bytes (empty structs, arrays of them) render as "{}" from nothing: without a budget,
// sequence<sequence<Empty>> turns 16 KB into 100 MB.
class Walk {
 public:
  Walk(Reader& reader, const detail::TypeFacts& facts, std::size_t sample_size)
      : reader_(reader),
        facts_(facts),
        text_budget_(kTextBudgetFloor + kTextBudgetPerByte * sample_size) {}

  // Appends one value per column of `type` (the flatten order).
  void emit(const TypeRef& type, std::size_t dim, std::vector<Value>& values) {
    if (!facts_.has_values(type)) return;  // only empty structs: no columns, no bytes
    if (dim < type.dims.size()) {
      for (std::uint32_t i = 0; i < type.dims[dim]; ++i) emit(type, dim + 1, values);
      return;
    }
    switch (type.kind) {
      case TypeKind::kString:
        values.emplace_back(read_string(reader_));
        return;
      case TypeKind::kEnum:
        values.emplace_back(read_enumerator(*type.enumeration, reader_));
        return;
      case TypeKind::kStruct:
        for (const Member& member : type.structure->members) emit(member.type, 0, values);
        return;
      case TypeKind::kSequence: {
        std::string text;
        TypeRef whole = type;
        whole.dims.clear();
        render(whole, 0, text);
        text_budget_ -= std::min(text_budget_, text.size());
        values.emplace_back(std::move(text));
        return;
      }
      default:
        values.push_back(read_primitive(type.kind, reader_));
        return;
    }
  }

 private:
  static constexpr std::size_t kTextBudgetFloor = 64 * 1024;
  static constexpr std::size_t kTextBudgetPerByte = 256;

  // Every loop that appends calls this before each element, so the text never runs more than
  // one element past the budget.
  void spend(const std::string& out) const {
    if (out.size() > text_budget_) {
      throw CdrError(reader_.position(),
                     "the sample expands to more than " + std::to_string(text_budget_) +
                         " characters of sequence text (at most " +
                         std::to_string(kTextBudgetPerByte) +
                         " per byte of the sample): a long sequence of elements that take no "
                         "bytes?");
    }
  }

  std::uint32_t read_sequence_count(const TypeRef& sequence) {
    const auto count = reader_.read<std::uint32_t>("a sequence length");
    // Elements of no size (empty structs) can be any number: the text budget bounds them.
    const std::size_t element_size = facts_.min_encoded_size(*sequence.element);
    if (element_size != 0 && count > reader_.remaining() / element_size) {
      throw CdrError(reader_.position(), "a sequence of " + std::to_string(count) +
                                             " elements does not fit in the " +
                                             std::to_string(reader_.remaining()) + " bytes left");
    }
    return count;
  }

  // Renders a value inside a sequence (JSON-like) into `out`.
  void render(const TypeRef& type, std::size_t dim, std::string& out) {
    if (dim < type.dims.size()) {
      out += '[';
      for (std::uint32_t i = 0; i < type.dims[dim]; ++i) {
        spend(out);
        if (i != 0) out += ',';
        render(type, dim + 1, out);
      }
      out += ']';
      return;
    }
    switch (type.kind) {
      case TypeKind::kString:
        append_json_string(read_string(reader_), out);
        return;
      case TypeKind::kEnum:
        append_json_string(read_enumerator(*type.enumeration, reader_), out);
        return;
      case TypeKind::kStruct: {
        out += '{';
        bool first = true;
        for (const Member& member : type.structure->members) {
          spend(out);
          if (!first) out += ',';
          first = false;
          append_json_string(member.name, out);
          out += ':';
          render(member.type, 0, out);
        }
        out += '}';
        return;
      }
      case TypeKind::kSequence: {
        const std::uint32_t count = read_sequence_count(type);
        out += '[';
        for (std::uint32_t i = 0; i < count; ++i) {
          spend(out);
          if (i != 0) out += ',';
          render(*type.element, 0, out);
        }
        out += ']';
        return;
      }
      case TypeKind::kChar:
        append_json_string(std::get<std::string>(read_primitive(type.kind, reader_)), out);
        return;
      default:
        out += format_value(read_primitive(type.kind, reader_), type.kind);
        return;
    }
  }

  Reader& reader_;
  const detail::TypeFacts& facts_;
  std::size_t text_budget_;  // what the sequences of this sample may still render
};

template <class Number>
std::string shortest(Number value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return {buffer, result.ptr};
}

}  // namespace

std::string format_value(const Value& value, TypeKind kind) {
  if (const auto* i = std::get_if<std::int64_t>(&value)) return std::to_string(*i);
  if (const auto* u = std::get_if<std::uint64_t>(&value)) return std::to_string(*u);
  if (const auto* b = std::get_if<bool>(&value)) return *b ? "true" : "false";
  if (const auto* d = std::get_if<double>(&value)) {
    return kind == TypeKind::kFloat ? shortest(static_cast<float>(*d)) : shortest(*d);
  }
  return std::get<std::string>(value);
}

Decoder::Decoder(const TypeLibrary& library, std::string_view type)
    : Decoder(library.struct_type(type)) {}

Decoder::Decoder(std::shared_ptr<const StructType> type)
    : type_(std::move(type)),
      facts_(std::make_shared<const detail::TypeFacts>(*type_)),
      columns_(flatten(*type_)) {}

std::vector<Value> Decoder::decode(std::span<const std::uint8_t> cdr_with_encapsulation) const {
  std::vector<Value> values;
  decode(cdr_with_encapsulation, values);
  return values;
}

std::size_t Decoder::decode(std::span<const std::uint8_t> cdr_with_encapsulation,
                            std::vector<Value>& values) const {
  values.clear();
  values.reserve(columns_.size());
  Reader reader(cdr_with_encapsulation);
  Walk walk(reader, *facts_, cdr_with_encapsulation.size());
  try {
    for (const Member& member : type_->members) walk.emit(member.type, 0, values);
  } catch (const CdrError& error) {
    if (columns_.empty()) throw;
    const std::size_t column = std::min(values.size(), columns_.size() - 1);
    throw CdrError(error.offset(), error.message() + " (" + type_->name + " column '" +
                                       columns_[column].path + "')");
  }
  if (reader.remaining() > kMaxTrailingPadding) {
    throw CdrError(reader.position(), std::to_string(reader.remaining()) +
                                          " bytes after the last member of " + type_->name +
                                          " (at most 3 bytes of padding are expected)");
  }
  return reader.position();
}

}  // namespace maglev::idl
