// Recursive-descent parser of the IDL subset described in type_library.hpp. Names are resolved
// as they are declared (IDL requires declaration before use), so every type a member refers to
// is complete when the member is parsed and the resolved model is built in one pass.

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "lexer.hpp"
#include "maglev/idl/error.hpp"
#include "maglev/idl/type_library.hpp"
#include "preprocessor.hpp"

namespace maglev::idl {

namespace {

using detail::Lexer;
using detail::Token;
using detail::TokenKind;

// A constant's value: integers (also chars and enumerators), floating, boolean, string.
using ConstValue = std::variant<std::int64_t, double, bool, std::string>;

constexpr std::size_t kMaxIncludeDepth = 64;
// Deeper nesting (parentheses, unary operators, sequence<, modules, array dimensions, and a type
// holding types that hold types) is refused: every walk over a type recurses once per level, so
// a hostile schema of a few kilobytes could otherwise exhaust the stack. Real IDL nests a few
// levels.
constexpr std::size_t kMaxNesting = 100;

const std::set<std::string, std::less<>>& keywords() {
  static const std::set<std::string, std::less<>> words = {
      "abstract",  "any",       "alias",      "attribute", "bitfield",    "bitmask",
      "bitset",    "boolean",   "case",       "char",      "component",   "connector",
      "const",     "consumes",  "context",    "custom",    "default",     "double",
      "emits",     "enum",      "eventtype",  "exception", "factory",     "FALSE",
      "finder",    "fixed",     "float",      "getraises", "getter",      "home",
      "import",    "in",        "inout",      "interface", "local",       "long",
      "manages",   "map",       "mirrorport", "module",    "multiple",    "native",
      "Object",    "octet",     "oneway",     "out",       "primarykey",  "private",
      "port",      "porttype",  "provides",   "public",    "publishes",   "raises",
      "readonly",  "setraises", "setter",     "sequence",  "short",       "string",
      "struct",    "supports",  "switch",     "TRUE",      "truncatable", "typedef",
      "typeid",    "typename",  "typeprefix", "unsigned",  "union",       "uses",
      "ValueBase", "valuetype", "void",       "wchar",     "wstring",     "int8",
      "uint8",     "int16",     "int32",      "int64",     "uint16",      "uint32",
      "uint64"};
  return words;
}

std::string describe(const Token& token) {
  switch (token.kind) {
    case TokenKind::kEnd:
      return "end of file";
    case TokenKind::kIdentifier:
      return "'" + token.text + "'";
    case TokenKind::kInteger:
    case TokenKind::kFloat:
      return "number " + token.text;
    case TokenKind::kChar:
      return "character literal";
    case TokenKind::kString:
      return "string literal";
    case TokenKind::kPunct:
      return "'" + token.text + "'";
    case TokenKind::kDirective:
      return "preprocessor directive";
  }
  return "token";
}

std::string describe(const ConstValue& value) {
  if (const auto* i = std::get_if<std::int64_t>(&value)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&value)) {
    char text[32];
    return {text, std::to_chars(text, text + sizeof text, *d).ptr};
  }
  if (const auto* b = std::get_if<bool>(&value)) return *b ? "TRUE" : "FALSE";
  return "\"" + std::get<std::string>(value) + "\"";
}

std::string join(const std::vector<std::string>& scope, std::size_t count) {
  std::string name;
  for (std::size_t i = 0; i < count; ++i) {
    if (i != 0) name += "::";
    name += scope[i];
  }
  return name;
}

std::string_view strip_global(std::string_view name) {
  return name.starts_with("::") ? name.substr(2) : name;
}

// Tokens of a file and of everything it includes, in order; each file is read once.
class TokenStream {
 public:
  TokenStream(std::string text, std::string label, const IncludeResolver& resolver)
      : resolver_(resolver) {
    seen_.insert(label);
    files_.emplace_back(std::move(text), std::move(label));
  }

  Token next() {
    while (true) {
      Token token = files_.back().next();
      if (token.kind == TokenKind::kEnd && files_.size() > 1) {
        files_.pop_back();
        continue;
      }
      if (token.kind != TokenKind::kDirective) return token;
      follow(token);
    }
  }

 private:
  void follow(const Token& directive) {
    const detail::Directive meaning = detail::classify_directive(directive);
    if (meaning.kind != detail::DirectiveKind::kInclude) return;
    if (!resolver_) {
      throw IdlError(directive.location(),
                     "cannot resolve #include \"" + meaning.target +
                         "\": no include resolver (a schema must be self-contained)");
    }
    std::optional<IncludedFile> found = resolver_(meaning.target, *directive.file);
    if (!found) {
      throw IdlError(directive.location(), "cannot find included file \"" + meaning.target + "\"");
    }
    if (!seen_.insert(found->label).second) return;
    if (files_.size() >= kMaxIncludeDepth) {
      throw IdlError(directive.location(), "#include nested too deeply");
    }
    files_.emplace_back(std::move(found->text), std::move(found->label));
  }

  const IncludeResolver& resolver_;
  std::vector<Lexer> files_;
  std::set<std::string, std::less<>> seen_;
};

struct Symbol {
  enum class Kind { kModule, kStruct, kEnum, kTypedef, kConst };
  Kind kind = Kind::kModule;
  SourceLocation where;
  std::shared_ptr<const StructType> structure;  // kStruct; null while only forward-declared
  std::shared_ptr<const EnumType> enumeration;  // kEnum
  TypeRef type;                                 // kTypedef
  ConstValue value;                             // kConst (enumerators are integer constants)
};

std::string_view symbol_kind_name(Symbol::Kind kind) {
  switch (kind) {
    case Symbol::Kind::kModule:
      return "module";
    case Symbol::Kind::kStruct:
      return "struct";
    case Symbol::Kind::kEnum:
      return "enum";
    case Symbol::Kind::kTypedef:
      return "typedef";
    case Symbol::Kind::kConst:
      return "constant";
  }
  return "name";
}

struct Annotation {
  std::string name;
  std::vector<Token> args;  // the tokens between the parentheses
  SourceLocation where;
};

// Where an annotation is written; each accepts different ones.
enum class Annotated { kModule, kStruct, kEnum, kEnumerator, kMember, kTypedef, kConst };

struct ScopedName {
  std::string text;  // as written, without a leading "::"
  bool absolute = false;
  Token first;  // for error positions
};

}  // namespace

class Parser {
 public:
  Parser(std::string_view text, std::string label, const IncludeResolver& resolver)
      : tokens_(std::string(text), label, resolver) {
    library_.label_ = std::move(label);
  }

  TypeLibrary run() {
    advance();
    while (current_.kind != TokenKind::kEnd) parse_definition();
    return std::move(library_);
  }

 private:
  // ---- nesting ----

  // One level of syntactic nesting for as long as it lives.
  class Nested {
   public:
    Nested(Parser& parser, const Token& at) : parser_(parser) {
      if (++parser_.nesting_ > kMaxNesting) fail_nesting(at);
    }
    ~Nested() { --parser_.nesting_; }
    Nested(const Nested&) = delete;
    Nested& operator=(const Nested&) = delete;

   private:
    Parser& parser_;
  };

  [[noreturn]] static void fail_nesting(const Token& at) {
    fail(at, "nesting deeper than " + std::to_string(kMaxNesting) + " levels");
  }

  // Levels a walk over values of `type` descends: one per array dimension, sequence and struct.
  // The parts were checked when they were made, so this recursion is bounded.
  std::size_t type_depth(const TypeRef& type) const {
    std::size_t depth = type.dims.size();
    if (type.kind == TypeKind::kSequence) depth += 1 + type_depth(*type.element);
    if (type.kind == TypeKind::kStruct) {
      const auto found = struct_depths_.find(type.structure.get());
      depth += 1 + (found == struct_depths_.end() ? 0 : found->second);
    }
    return depth;
  }

  std::size_t check_depth(const TypeRef& type, const Token& at) const {
    const std::size_t depth = type_depth(type);
    if (depth > kMaxNesting) fail_nesting(at);
    return depth;
  }

  // ---- tokens ----

  void advance() {
    previous_ = std::move(current_);
    if (lookahead_) {
      current_ = std::move(*lookahead_);
      lookahead_.reset();
    } else {
      current_ = tokens_.next();
    }
  }

  const Token& peek_next() {
    if (!lookahead_) lookahead_ = tokens_.next();
    return *lookahead_;
  }

  [[noreturn]] static void fail(const Token& at, const std::string& message) {
    throw IdlError(at.location(), message);
  }
  [[noreturn]] static void fail(const SourceLocation& at, const std::string& message) {
    throw IdlError(at, message);
  }

  bool is_keyword(std::string_view word) const {
    return current_.kind == TokenKind::kIdentifier && !current_.escaped && current_.text == word;
  }

  static bool is_reserved(const Token& token) {
    return token.kind == TokenKind::kIdentifier && !token.escaped &&
           keywords().contains(token.text);
  }

  bool accept(std::string_view punct) {
    if (!current_.is_punct(punct)) return false;
    advance();
    return true;
  }

  void expect(std::string_view punct, const std::string& context) {
    if (!current_.is_punct(punct)) {
      fail(current_,
           "expected '" + std::string(punct) + "' " + context + ", got " + describe(current_));
    }
    advance();
  }

  Token expect_identifier(const std::string& what) {
    if (current_.kind != TokenKind::kIdentifier) {
      fail(current_, "expected " + what + ", got " + describe(current_));
    }
    if (is_reserved(current_)) {
      fail(current_, "expected " + what + ", got the keyword '" + current_.text + "'");
    }
    Token name = current_;
    advance();
    return name;
  }

  // Two tokens written with nothing between them ("<<", ">>" are lexed as two tokens so that
  // sequence<sequence<long>> closes properly).
  static bool adjacent(const Token& a, const Token& b) {
    return a.file == b.file && a.end == b.begin;
  }

  // ---- names and symbols ----

  std::string qualify(std::string_view name) const {
    std::string qualified = join(scope_, scope_.size());
    if (!qualified.empty()) qualified += "::";
    qualified += name;
    return qualified;
  }

  ScopedName parse_scoped_name(const std::string& what) {
    ScopedName name;
    name.first = current_;
    if (accept("::")) name.absolute = true;
    name.text = expect_identifier(what).text;
    while (current_.is_punct("::")) {
      advance();
      name.text += "::" + expect_identifier(what).text;
    }
    return name;
  }

  const Symbol* lookup(const ScopedName& name) const {
    if (name.absolute) return find_symbol(name.text);
    for (std::size_t depth = scope_.size() + 1; depth-- > 0;) {
      std::string candidate = join(scope_, depth);
      if (!candidate.empty()) candidate += "::";
      candidate += name.text;
      if (const Symbol* symbol = find_symbol(candidate)) return symbol;
    }
    return nullptr;
  }

  const Symbol* find_symbol(std::string_view qualified) const {
    const auto it = symbols_.find(qualified);
    return it == symbols_.end() ? nullptr : &it->second;
  }

  Symbol& declare(const std::string& qualified, Symbol symbol, const Token& at) {
    if (const Symbol* existing = find_symbol(qualified)) {
      fail(at, "'" + qualified + "' is already declared (as a " +
                   std::string(symbol_kind_name(existing->kind)) + " at " +
                   format_location(existing->where) + ")");
    }
    symbol.where = at.location();
    return symbols_.emplace(qualified, std::move(symbol)).first->second;
  }

  // ---- annotations ----

  std::vector<Annotation> parse_annotations() {
    std::vector<Annotation> annotations;
    while (current_.is_punct("@")) {
      Annotation annotation;
      annotation.where = current_.location();
      advance();
      if (is_keyword("annotation")) fail(current_, "annotation declarations are not supported");
      accept("::");  // @::key is @key
      // Annotation names may be keywords (@default).
      if (current_.kind != TokenKind::kIdentifier) {
        fail(current_, "expected an annotation name after '@', got " + describe(current_));
      }
      annotation.name += current_.text;
      advance();
      while (current_.is_punct("::")) {
        advance();
        if (current_.kind != TokenKind::kIdentifier) {
          fail(current_, "expected an annotation name, got " + describe(current_));
        }
        annotation.name += "::" + current_.text;
        advance();
      }
      if (current_.is_punct("(")) {  // no member type starts with "("
        const Token open = current_;
        advance();
        int depth = 1;
        while (true) {
          if (current_.kind == TokenKind::kEnd) fail(open, "unterminated annotation parameters");
          if (current_.is_punct("(")) ++depth;
          if (current_.is_punct(")") && --depth == 0) break;
          annotation.args.push_back(current_);
          advance();
        }
        advance();
      }
      annotations.push_back(std::move(annotation));
    }
    return annotations;
  }

  static bool bool_argument(const Annotation& annotation) {
    if (annotation.args.empty()) return true;
    if (annotation.args.size() == 1 && annotation.args[0].kind == TokenKind::kIdentifier) {
      const std::string& word = annotation.args[0].text;
      if (word == "TRUE" || word == "true") return true;
      if (word == "FALSE" || word == "false") return false;
    }
    fail(annotation.where, "@" + annotation.name + " takes TRUE or FALSE");
  }

  // Returns whether the annotations make a member a key; rejects the ones that would change
  // the layout (or that Fast DDS 2.9 does not implement) and unknown ones.
  static bool check_annotations(const std::vector<Annotation>& annotations, Annotated where,
                                const std::string& subject) {
    static const std::set<std::string, std::less<>> ignored = {"id",
                                                               "autoid",
                                                               "hashid",
                                                               "default",
                                                               "default_literal",
                                                               "min",
                                                               "max",
                                                               "range",
                                                               "unit",
                                                               "verbatim",
                                                               "topic",
                                                               "nested",
                                                               "final",
                                                               "must_understand",
                                                               "ignore_literal_names",
                                                               "try_construct",
                                                               "service",
                                                               "oneway",
                                                               "ami"};
    static const std::set<std::string, std::less<>> layout_changing = {
        "external",       "appendable",          "mutable", "value", "bit_bound", "position",
        "non_serialized", "data_representation", "shared"};
    bool key = false;
    for (const Annotation& annotation : annotations) {
      const std::string name(strip_global(annotation.name));
      if (name == "key" || name == "Key") {
        if (where != Annotated::kMember) {
          fail(annotation.where, "@key applies to struct members only (" + subject + ")");
        }
        key = bool_argument(annotation);
      } else if (name == "optional") {
        if (!bool_argument(annotation)) continue;
        fail(annotation.where,
             "@optional is not supported (" + subject +
                 "): Fast DDS 2.9 writes such a member as a plain one while other DDS "
                 "implementations add a presence flag; declare it without @optional");
      } else if (name == "extensibility") {
        const bool final_kind = annotation.args.size() == 1 && annotation.args[0].text == "FINAL";
        if (!final_kind) {
          fail(annotation.where, "only @extensibility(FINAL) is supported (" + subject +
                                     "): appendable and mutable types change the CDR layout");
        }
      } else if (ignored.contains(name)) {
        continue;
      } else if (layout_changing.contains(name)) {
        fail(annotation.where, "@" + name + " is not supported (" + subject +
                                   "): it changes the CDR layout or is not implemented by "
                                   "Fast DDS 2.9");
      } else {
        fail(annotation.where, "unknown annotation @" + name + " (" + subject + ")");
      }
    }
    return key;
  }

  // ---- definitions ----

  void parse_definition() {
    const std::vector<Annotation> annotations = parse_annotations();
    if (current_.kind != TokenKind::kIdentifier || current_.escaped) {
      fail(current_, "expected a definition (module, struct, enum, typedef or const), got " +
                         describe(current_));
    }
    const std::string word = current_.text;
    std::string what;
    if (word == "module") {
      what = parse_module(annotations);
    } else if (word == "struct") {
      what = parse_struct(annotations);
    } else if (word == "enum") {
      what = parse_enum(annotations);
    } else if (word == "typedef") {
      what = parse_typedef(annotations);
    } else if (word == "const") {
      what = parse_const(annotations);
    } else if (word == "union") {
      fail(current_, "unions are not supported yet");
    } else if (word == "bitset" || word == "bitmask") {
      fail(current_, word + " is not supported");
    } else if (word == "interface" || word == "exception" || word == "valuetype" ||
               word == "native" || word == "abstract" || word == "local" || word == "custom" ||
               word == "eventtype" || word == "component" || word == "home" || word == "porttype" ||
               word == "connector" || word == "import" || word == "typeid" ||
               word == "typeprefix") {
      fail(current_, "'" + word + "' declarations are not supported (data types only)");
    } else {
      fail(current_, "expected a definition (module, struct, enum, typedef or const), got " +
                         describe(current_));
    }
    expect(";", "after " + what);
  }

  std::string parse_module(const std::vector<Annotation>& annotations) {
    const Nested nested(*this, current_);
    advance();
    const Token name = expect_identifier("a module name");
    check_annotations(annotations, Annotated::kModule, "module " + name.text);
    const std::string qualified = qualify(name.text);
    const Symbol* existing = find_symbol(qualified);
    if (existing == nullptr) {
      declare(qualified, Symbol{}, name);
    } else if (existing->kind != Symbol::Kind::kModule) {
      fail(name, "'" + qualified + "' is already declared (as a " +
                     std::string(symbol_kind_name(existing->kind)) + " at " +
                     format_location(existing->where) + ")");
    }  // else: a module may be reopened
    expect("{", "after module " + name.text);
    scope_.push_back(name.text);
    while (!current_.is_punct("}")) {
      if (current_.kind == TokenKind::kEnd) {
        fail(current_, "expected '}' to close module " + name.text + ", got end of file");
      }
      parse_definition();
    }
    scope_.pop_back();
    advance();
    return "module " + name.text;
  }

  std::string parse_struct(const std::vector<Annotation>& annotations) {
    advance();
    const Token name = expect_identifier("a struct name");
    check_annotations(annotations, Annotated::kStruct, "struct " + name.text);
    const std::string qualified = qualify(name.text);

    Symbol* symbol = nullptr;
    if (const Symbol* existing = find_symbol(qualified)) {
      if (existing->kind != Symbol::Kind::kStruct || existing->structure) {
        fail(name, "'" + qualified + "' is already declared (as a " +
                       std::string(symbol_kind_name(existing->kind)) + " at " +
                       format_location(existing->where) + ")");
      }
      symbol = &symbols_.find(qualified)->second;  // completing a forward declaration
    } else {
      Symbol declared;
      declared.kind = Symbol::Kind::kStruct;
      symbol = &declare(qualified, std::move(declared), name);
    }
    if (current_.is_punct(";")) return "struct " + name.text;  // forward declaration

    auto type = std::make_shared<StructType>();
    type->name = qualified;
    if (accept(":")) {
      const ScopedName base_name = parse_scoped_name("a base struct name");
      const TypeRef base = resolve_type(base_name);
      if (base.kind != TypeKind::kStruct || !base.dims.empty()) {
        fail(base_name.first,
             "the base of struct " + name.text + " must be a struct, not " + type_name(base));
      }
      type->members = base.structure->members;  // Fast DDS serialises the base first
    }
    expect("{", "to open struct " + name.text);
    while (!current_.is_punct("}")) {
      if (current_.kind == TokenKind::kEnd) {
        fail(current_, "expected '}' to close struct " + name.text + ", got end of file");
      }
      parse_member(*type);
    }
    advance();
    std::size_t depth = 0;
    for (const Member& member : type->members) depth = std::max(depth, type_depth(member.type));
    if (depth + 1 > kMaxNesting) fail_nesting(name);
    struct_depths_.emplace(type.get(), depth);
    symbol->where = name.location();
    symbol->structure = type;
    library_.structs_.emplace(qualified, type);
    library_.struct_list_.push_back(type);
    return "struct " + name.text;
  }

  void parse_member(StructType& type) {
    const std::vector<Annotation> annotations = parse_annotations();
    const TypeRef base = parse_type_spec();
    std::vector<Member> declared;
    do {
      const Token name = expect_identifier("a member name");
      TypeRef member_type = base;
      std::vector<std::uint32_t> dims = parse_array_dims();
      dims.insert(dims.end(), base.dims.begin(), base.dims.end());
      member_type.dims = std::move(dims);
      check_depth(member_type, name);
      const auto same_name = [&](const Member& m) { return m.name == name.text; };
      if (std::any_of(type.members.begin(), type.members.end(), same_name) ||
          std::any_of(declared.begin(), declared.end(), same_name)) {
        fail(name, "duplicate member '" + name.text + "' in struct " + type.name);
      }
      declared.push_back({name.text, std::move(member_type), false});
    } while (accept(","));
    const bool key = check_annotations(annotations, Annotated::kMember,
                                       "member '" + declared.front().name + "'");
    expect(";", "after member '" + declared.back().name + "'");
    for (Member& member : declared) {
      member.key = key;
      type.members.push_back(std::move(member));
    }
  }

  std::string parse_enum(const std::vector<Annotation>& annotations) {
    advance();
    const Token name = expect_identifier("an enum name");
    check_annotations(annotations, Annotated::kEnum, "enum " + name.text);
    const std::string qualified = qualify(name.text);
    auto type = std::make_shared<EnumType>();
    type->name = qualified;
    Symbol symbol;
    symbol.kind = Symbol::Kind::kEnum;
    Symbol& declared = declare(qualified, std::move(symbol), name);

    expect("{", "to open enum " + name.text);
    while (true) {
      const std::vector<Annotation> enumerator_annotations = parse_annotations();
      const Token enumerator = expect_identifier("an enumerator");
      check_annotations(enumerator_annotations, Annotated::kEnumerator,
                        "enumerator " + enumerator.text);
      Symbol constant;
      constant.kind = Symbol::Kind::kConst;
      constant.value = static_cast<std::int64_t>(type->enumerators.size());
      declare(qualify(enumerator.text), std::move(constant), enumerator);  // the enclosing scope
      type->enumerators.push_back(enumerator.text);
      if (!accept(",")) break;
      if (current_.is_punct("}")) break;  // a trailing comma
    }
    expect("}", "to close enum " + name.text);
    declared.enumeration = type;
    library_.enums_.emplace(qualified, std::move(type));
    return "enum " + name.text;
  }

  std::string parse_typedef(const std::vector<Annotation>& annotations) {
    advance();
    const TypeRef base = parse_type_spec();
    std::string last;
    do {
      const Token name = expect_identifier("a typedef name");
      check_annotations(annotations, Annotated::kTypedef, "typedef " + name.text);
      Symbol symbol;
      symbol.kind = Symbol::Kind::kTypedef;
      symbol.type = base;
      std::vector<std::uint32_t> dims = parse_array_dims();
      dims.insert(dims.end(), base.dims.begin(), base.dims.end());
      symbol.type.dims = std::move(dims);
      check_depth(symbol.type, name);
      declare(qualify(name.text), std::move(symbol), name);
      last = name.text;
    } while (accept(","));
    return "typedef " + last;
  }

  std::string parse_const(const std::vector<Annotation>& annotations) {
    advance();
    const Token type_start = current_;
    const TypeRef type = parse_type_spec();
    if (!type.dims.empty() || type.kind == TypeKind::kSequence || type.kind == TypeKind::kStruct) {
      fail(type_start, "a constant cannot be of type " + type_name(type));
    }
    const Token name = expect_identifier("a constant name");
    check_annotations(annotations, Annotated::kConst, "constant " + name.text);
    expect("=", "after constant " + name.text);
    const Token value_start = current_;
    ConstValue value = parse_expression(true);
    value = convert_constant(value, type, value_start, name.text);
    Symbol symbol;
    symbol.kind = Symbol::Kind::kConst;
    symbol.value = std::move(value);
    declare(qualify(name.text), std::move(symbol), name);
    return "constant " + name.text;
  }

  static ConstValue convert_constant(const ConstValue& value, const TypeRef& type, const Token& at,
                                     const std::string& name) {
    const auto mismatch = [&]() {
      fail(at,
           "constant " + name + " of type " + type_name(type) + " cannot hold " + describe(value));
    };
    const auto* integer = std::get_if<std::int64_t>(&value);
    const auto in_range = [&](std::int64_t low, std::int64_t high) {
      if (integer == nullptr || *integer < low || *integer > high) mismatch();
      return value;
    };
    constexpr auto kMax64 = std::numeric_limits<std::int64_t>::max();
    constexpr auto kMin64 = std::numeric_limits<std::int64_t>::min();
    switch (type.kind) {
      case TypeKind::kBoolean:
        if (!std::holds_alternative<bool>(value)) mismatch();
        return value;
      case TypeKind::kChar:
      case TypeKind::kOctet:
      case TypeKind::kUInt8:
        return in_range(0, 255);
      case TypeKind::kInt8:
        return in_range(-128, 127);
      case TypeKind::kInt16:
        return in_range(-32768, 32767);
      case TypeKind::kUInt16:
        return in_range(0, 65535);
      case TypeKind::kInt32:
        return in_range(-2147483648LL, 2147483647LL);
      case TypeKind::kUInt32:
        return in_range(0, 4294967295LL);
      case TypeKind::kInt64:
        return in_range(kMin64, kMax64);
      case TypeKind::kUInt64:
        return in_range(0, kMax64);
      case TypeKind::kFloat:
      case TypeKind::kDouble:
        if (integer != nullptr) return static_cast<double>(*integer);
        if (!std::holds_alternative<double>(value)) mismatch();
        return value;
      case TypeKind::kString:
        if (!std::holds_alternative<std::string>(value)) mismatch();
        return value;
      case TypeKind::kEnum:
        return in_range(0, static_cast<std::int64_t>(type.enumeration->enumerators.size()) - 1);
      case TypeKind::kSequence:
      case TypeKind::kStruct:
        mismatch();
    }
    return value;
  }

  // ---- types ----

  TypeRef parse_type_spec() {
    const Token start = current_;
    if (current_.kind != TokenKind::kIdentifier && !current_.is_punct("::")) {
      fail(current_, "expected a type, got " + describe(current_));
    }
    const auto primitive = [&](TypeKind kind) {
      advance();
      TypeRef type;
      type.kind = kind;
      return type;
    };
    if (!current_.escaped && current_.kind == TokenKind::kIdentifier) {
      const std::string& word = current_.text;
      static const std::map<std::string, TypeKind, std::less<>> simple = {
          {"boolean", TypeKind::kBoolean}, {"char", TypeKind::kChar},
          {"octet", TypeKind::kOctet},     {"int8", TypeKind::kInt8},
          {"uint8", TypeKind::kUInt8},     {"short", TypeKind::kInt16},
          {"int16", TypeKind::kInt16},     {"uint16", TypeKind::kUInt16},
          {"int32", TypeKind::kInt32},     {"uint32", TypeKind::kUInt32},
          {"int64", TypeKind::kInt64},     {"uint64", TypeKind::kUInt64},
          {"float", TypeKind::kFloat},     {"double", TypeKind::kDouble}};
      if (const auto it = simple.find(word); it != simple.end()) return primitive(it->second);
      if (word == "long") {
        advance();
        if (is_keyword("long")) return primitive(TypeKind::kInt64);
        if (is_keyword("double")) fail(start, "long double is not supported");
        TypeRef type;
        type.kind = TypeKind::kInt32;
        return type;
      }
      if (word == "unsigned") {
        advance();
        if (is_keyword("short")) return primitive(TypeKind::kUInt16);
        if (!is_keyword("long")) {
          fail(current_, "expected 'short' or 'long' after 'unsigned', got " + describe(current_));
        }
        advance();
        if (is_keyword("long")) return primitive(TypeKind::kUInt64);
        TypeRef type;
        type.kind = TypeKind::kUInt32;
        return type;
      }
      if (word == "string") {
        advance();
        TypeRef type;
        type.kind = TypeKind::kString;
        if (accept("<")) {
          type.bound = parse_positive("a string bound");
          expect(">", "to close string<");
        }
        return type;
      }
      if (word == "sequence") {
        const Nested nested(*this, start);
        advance();
        expect("<", "after 'sequence'");
        TypeRef type;
        type.kind = TypeKind::kSequence;
        type.element = std::make_shared<const TypeRef>(parse_type_spec());
        if (accept(",")) type.bound = parse_positive("a sequence bound");
        expect(">", "to close sequence<");
        check_depth(type, start);
        return type;
      }
      if (word == "wchar" || word == "wstring") fail(start, "wchar and wstring are not supported");
      if (word == "fixed") fail(start, "fixed-point types are not supported");
      if (word == "map") fail(start, "maps are not supported yet");
      if (word == "any" || word == "Object" || word == "ValueBase") {
        fail(start, "'" + word + "' is not supported");
      }
      if (is_reserved(current_)) {
        fail(start, "expected a type, got the keyword '" + word + "'");
      }
    }
    return resolve_type(parse_scoped_name("a type name"));
  }

  TypeRef resolve_type(const ScopedName& name) const {
    const Symbol* symbol = lookup(name);
    if (symbol == nullptr) fail(name.first, "unknown type '" + name.text + "'");
    TypeRef type;
    switch (symbol->kind) {
      case Symbol::Kind::kStruct:
        if (!symbol->structure) {
          fail(name.first, "struct '" + name.text +
                               "' is used before its definition (recursive and "
                               "forward-declared types are not supported)");
        }
        type.kind = TypeKind::kStruct;
        type.structure = symbol->structure;
        return type;
      case Symbol::Kind::kEnum:
        type.kind = TypeKind::kEnum;
        type.enumeration = symbol->enumeration;
        return type;
      case Symbol::Kind::kTypedef:
        return symbol->type;
      case Symbol::Kind::kModule:
      case Symbol::Kind::kConst:
        fail(name.first, "'" + name.text + "' is a " + std::string(symbol_kind_name(symbol->kind)) +
                             ", not a type");
    }
    return type;
  }

  std::vector<std::uint32_t> parse_array_dims() {
    std::vector<std::uint32_t> dims;
    while (current_.is_punct("[")) {
      if (dims.size() == kMaxNesting) fail_nesting(current_);
      advance();
      dims.push_back(parse_positive("an array size"));
      expect("]", "to close the array size");
    }
    return dims;
  }

  std::uint32_t parse_positive(const std::string& what) {
    const Token start = current_;
    const ConstValue value = parse_expression(false);
    const auto* integer = std::get_if<std::int64_t>(&value);
    if (integer == nullptr || *integer <= 0 || *integer > 0xFFFFFFFFLL) {
      fail(start, what + " must be a positive integer, got " + describe(value));
    }
    return static_cast<std::uint32_t>(*integer);
  }

  // ---- constant expressions ----
  // Integers are 64-bit signed (overflow is an error); an integer and a floating operand give
  // a floating result. `allow_shift_right` is off inside sequence<...> and string<...>, where
  // '>' closes the bound; parentheses turn it back on.

  using BinaryOp = ConstValue (Parser::*)(const ConstValue&, const ConstValue&, const Token&);

  ConstValue parse_expression(bool allow_shift_right) { return parse_binary(0, allow_shift_right); }

  ConstValue parse_binary(int level, bool allow_shift_right) {
    static const std::vector<std::vector<std::string>> levels = {
        {"|"}, {"^"}, {"&"}, {"<<", ">>"}, {"+", "-"}, {"*", "/", "%"}};
    if (level == static_cast<int>(levels.size())) return parse_unary(allow_shift_right);
    ConstValue left = parse_binary(level + 1, allow_shift_right);
    while (true) {
      const std::string op = current_binary_operator(allow_shift_right);
      const auto& ops = levels[static_cast<std::size_t>(level)];
      if (op.empty() || std::find(ops.begin(), ops.end(), op) == ops.end()) return left;
      const Token at = current_;
      advance();
      if (op.size() == 2) advance();  // the second '<' or '>'
      const ConstValue right = parse_binary(level + 1, allow_shift_right);
      left = apply(op, left, right, at);
    }
  }

  std::string current_binary_operator(bool allow_shift_right) {
    if (current_.kind != TokenKind::kPunct) return {};
    const std::string& t = current_.text;
    if (t == "<" || t == ">") {
      if (t == ">" && !allow_shift_right) return {};
      const Token& next = peek_next();
      if (next.is_punct(t) && adjacent(current_, next)) return t + t;
      return {};
    }
    if (t == "|" || t == "^" || t == "&" || t == "+" || t == "-" || t == "*" || t == "/" ||
        t == "%") {
      return t;
    }
    return {};
  }

  static ConstValue apply(const std::string& op, const ConstValue& left, const ConstValue& right,
                          const Token& at) {
    const auto* li = std::get_if<std::int64_t>(&left);
    const auto* ri = std::get_if<std::int64_t>(&right);
    if (li != nullptr && ri != nullptr) {
      const std::int64_t a = *li;
      const std::int64_t b = *ri;
      std::int64_t result = 0;
      bool overflow = false;
      if (op == "+") overflow = __builtin_add_overflow(a, b, &result);
      if (op == "-") overflow = __builtin_sub_overflow(a, b, &result);
      if (op == "*") overflow = __builtin_mul_overflow(a, b, &result);
      if (op == "/" || op == "%") {
        if (b == 0) fail(at, "division by zero in a constant expression");
        overflow = a == std::numeric_limits<std::int64_t>::min() && b == -1;
        if (!overflow) result = op == "/" ? a / b : a % b;
      }
      if (op == "|") result = a | b;
      if (op == "^") result = a ^ b;
      if (op == "&") result = a & b;
      if (op == "<<" || op == ">>") {
        if (b < 0 || b > 63) fail(at, "shift by " + std::to_string(b) + " is out of range");
        if (op == ">>") {
          result = a >> b;
        } else {
          const auto shifted = static_cast<std::uint64_t>(a) << b;
          result = static_cast<std::int64_t>(shifted);
          overflow = a < 0 || (result >> b) != a;
        }
      }
      if (overflow) fail(at, "integer overflow in a constant expression");
      return result;
    }
    const bool numeric = (li != nullptr || std::holds_alternative<double>(left)) &&
                         (ri != nullptr || std::holds_alternative<double>(right));
    if (!numeric || !(op == "+" || op == "-" || op == "*" || op == "/")) {
      fail(at, "operator " + op + " cannot be applied to " + describe(left) + " and " +
                   describe(right));
    }
    const double a = li != nullptr ? static_cast<double>(*li) : std::get<double>(left);
    const double b = ri != nullptr ? static_cast<double>(*ri) : std::get<double>(right);
    if (op == "+") return a + b;
    if (op == "-") return a - b;
    if (op == "*") return a * b;
    return a / b;
  }

  ConstValue parse_unary(bool allow_shift_right) {
    if (current_.is_punct("-") || current_.is_punct("+") || current_.is_punct("~")) {
      const Token op = current_;
      const Nested nested(*this, op);
      advance();
      const ConstValue operand = parse_unary(allow_shift_right);
      if (const auto* i = std::get_if<std::int64_t>(&operand)) {
        if (op.text == "+") return *i;
        if (op.text == "~") return ~*i;
        if (*i == std::numeric_limits<std::int64_t>::min()) {
          fail(op, "integer overflow in a constant expression");
        }
        return -*i;
      }
      if (const auto* d = std::get_if<double>(&operand); d != nullptr && op.text != "~") {
        return op.text == "-" ? -*d : *d;
      }
      fail(op, "operator " + op.text + " cannot be applied to " + describe(operand));
    }
    return parse_primary();
  }

  ConstValue parse_primary() {
    const Token token = current_;
    switch (token.kind) {
      case TokenKind::kInteger: {
        advance();
        return parse_integer_literal(token);
      }
      case TokenKind::kFloat: {
        advance();
        double value = 0;
        const char* first = token.text.data();
        const char* last = first + token.text.size();
        const auto [end, error] = std::from_chars(first, last, value);
        if (error != std::errc() || end != last) fail(token, "malformed number " + token.text);
        return value;
      }
      case TokenKind::kChar:
        advance();
        return static_cast<std::int64_t>(static_cast<unsigned char>(token.text[0]));
      case TokenKind::kString: {
        std::string text;
        while (current_.kind == TokenKind::kString) {  // adjacent literals concatenate
          text += current_.text;
          advance();
        }
        return text;
      }
      case TokenKind::kPunct:
        if (token.is_punct("(")) {
          const Nested nested(*this, token);
          advance();
          ConstValue value = parse_expression(true);
          expect(")", "to close the parenthesis");
          return value;
        }
        if (!token.is_punct("::")) break;
        [[fallthrough]];
      case TokenKind::kIdentifier: {
        if (token.kind == TokenKind::kIdentifier && !token.escaped) {
          if (token.text == "TRUE") {
            advance();
            return true;
          }
          if (token.text == "FALSE") {
            advance();
            return false;
          }
        }
        const ScopedName name = parse_scoped_name("a constant name");
        const Symbol* symbol = lookup(name);
        if (symbol == nullptr) fail(token, "unknown constant '" + name.text + "'");
        if (symbol->kind != Symbol::Kind::kConst) {
          fail(token, "'" + name.text + "' is a " + std::string(symbol_kind_name(symbol->kind)) +
                          ", not a constant");
        }
        return symbol->value;
      }
      default:
        break;
    }
    fail(token, "expected a constant expression, got " + describe(token));
  }

  static ConstValue parse_integer_literal(const Token& token) {
    std::string_view digits = token.text;
    int base = 10;
    if (digits.size() > 2 && (digits[1] == 'x' || digits[1] == 'X')) {
      base = 16;
      digits.remove_prefix(2);
    } else if (digits.size() > 1 && digits[0] == '0') {
      base = 8;
      digits.remove_prefix(1);
    }
    std::uint64_t value = 0;
    const auto [end, error] =
        std::from_chars(digits.data(), digits.data() + digits.size(), value, base);
    if (error == std::errc::result_out_of_range ||
        value > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
      fail(token, "integer literal " + token.text + " is too large");
    }
    if (error != std::errc() || end != digits.data() + digits.size()) {
      fail(token, "malformed integer literal " + token.text);
    }
    return static_cast<std::int64_t>(value);
  }

  TokenStream tokens_;
  Token current_;
  Token previous_;
  std::optional<Token> lookahead_;
  std::size_t nesting_ = 0;
  std::map<const StructType*, std::size_t> struct_depths_;  // levels below each struct
  std::vector<std::string> scope_;
  std::map<std::string, Symbol, std::less<>> symbols_;
  TypeLibrary library_;
};

TypeLibrary TypeLibrary::parse(std::string_view text, std::string file_label,
                               const IncludeResolver& resolver) {
  return Parser(text, std::move(file_label), resolver).run();
}

const StructType* TypeLibrary::find_struct(std::string_view name) const {
  const auto it = structs_.find(strip_global(name));
  return it == structs_.end() ? nullptr : it->second.get();
}

const EnumType* TypeLibrary::find_enum(std::string_view name) const {
  const auto it = enums_.find(strip_global(name));
  return it == enums_.end() ? nullptr : it->second.get();
}

std::shared_ptr<const StructType> TypeLibrary::struct_type(std::string_view name) const {
  const auto it = structs_.find(strip_global(name));
  if (it == structs_.end()) {
    throw IdlError({label_, 0, 0}, "no struct named '" + std::string(name) + "'");
  }
  return it->second;
}

}  // namespace maglev::idl
