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

// A lower bound of a value's encoded size (alignment ignored), saturating: it tells whether a
// sequence count can be genuine before anything is allocated for it.
std::size_t min_encoded_size(const TypeRef& type) {
  constexpr std::size_t kCap = std::numeric_limits<std::size_t>::max() / 2;
  std::size_t size = 0;
  switch (type.kind) {
    case TypeKind::kString:
    case TypeKind::kEnum:
    case TypeKind::kSequence:
      size = 4;
      break;
    case TypeKind::kStruct:
      for (const Member& member : type.structure->members) {
        size = std::min(kCap, size + min_encoded_size(member.type));
      }
      break;
    default:
      size = primitive_size(type.kind);
      break;
  }
  for (const std::uint32_t dim : type.dims) {
    size = size > kCap / std::max<std::size_t>(dim, 1) ? kCap : size * dim;
  }
  return size;
}

std::uint32_t read_sequence_count(const TypeRef& sequence, Reader& reader) {
  const auto count = reader.read<std::uint32_t>("a sequence length");
  const std::size_t element_size = std::max<std::size_t>(1, min_encoded_size(*sequence.element));
  if (count > reader.remaining() / element_size) {
    throw CdrError(reader.position(), "a sequence of " + std::to_string(count) +
                                          " elements does not fit in the " +
                                          std::to_string(reader.remaining()) + " bytes left");
  }
  return count;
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

// Renders a value inside a sequence (JSON-like) into `out`.
void render(const TypeRef& type, std::size_t dim, Reader& reader, std::string& out) {
  if (dim < type.dims.size()) {
    out += '[';
    for (std::uint32_t i = 0; i < type.dims[dim]; ++i) {
      if (i != 0) out += ',';
      render(type, dim + 1, reader, out);
    }
    out += ']';
    return;
  }
  switch (type.kind) {
    case TypeKind::kString:
      append_json_string(read_string(reader), out);
      return;
    case TypeKind::kEnum:
      append_json_string(read_enumerator(*type.enumeration, reader), out);
      return;
    case TypeKind::kStruct: {
      out += '{';
      bool first = true;
      for (const Member& member : type.structure->members) {
        if (!first) out += ',';
        first = false;
        append_json_string(member.name, out);
        out += ':';
        render(member.type, 0, reader, out);
      }
      out += '}';
      return;
    }
    case TypeKind::kSequence: {
      const std::uint32_t count = read_sequence_count(type, reader);
      out += '[';
      for (std::uint32_t i = 0; i < count; ++i) {
        if (i != 0) out += ',';
        render(*type.element, 0, reader, out);
      }
      out += ']';
      return;
    }
    case TypeKind::kChar:
      append_json_string(std::get<std::string>(read_primitive(type.kind, reader)), out);
      return;
    default:
      out += format_value(read_primitive(type.kind, reader), type.kind);
      return;
  }
}

// Appends one value per column of `type` (the flatten order).
void emit(const TypeRef& type, std::size_t dim, Reader& reader, std::vector<Value>& values) {
  if (dim < type.dims.size()) {
    for (std::uint32_t i = 0; i < type.dims[dim]; ++i) emit(type, dim + 1, reader, values);
    return;
  }
  switch (type.kind) {
    case TypeKind::kString:
      values.emplace_back(read_string(reader));
      return;
    case TypeKind::kEnum:
      values.emplace_back(read_enumerator(*type.enumeration, reader));
      return;
    case TypeKind::kStruct:
      for (const Member& member : type.structure->members) emit(member.type, 0, reader, values);
      return;
    case TypeKind::kSequence: {
      std::string text;
      TypeRef whole = type;
      whole.dims.clear();
      render(whole, 0, reader, text);
      values.emplace_back(std::move(text));
      return;
    }
    default:
      values.push_back(read_primitive(type.kind, reader));
      return;
  }
}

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
    : type_(std::move(type)), columns_(flatten(*type_)) {}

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
  try {
    for (const Member& member : type_->members) emit(member.type, 0, reader, values);
  } catch (const CdrError& error) {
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
