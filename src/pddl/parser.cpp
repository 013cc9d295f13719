#include "ctamp/pddl/parser.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <unordered_map>

#include "lexer.hpp"

namespace ctamp::pddl {

using detail::Token;
using K = Token::Kind;

std::string read_text_file(const std::string& path, std::size_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ParseError({path, 0, 0}, "cannot open file for reading: it is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError({path, 0, 0}, "cannot open file for reading");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw ParseError({path, 0, 0}, "cannot read file (is it a directory?)");
  if (static_cast<std::size_t>(size) > max_bytes) {
    throw ParseError({path, 0, 0}, "file is " + std::to_string(size) + " bytes, over the limit of " +
                                       std::to_string(max_bytes) + " bytes");
  }
  in.seekg(0, std::ios::beg);
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), size);
  if (!in && size > 0) throw ParseError({path, 0, 0}, "cannot read file (is it a directory?)");
  return text;
}

namespace {

// Requirements we accept, mapped to the flags they imply.
const std::unordered_map<std::string, std::uint32_t>& supported_requirements() {
  static const std::unordered_map<std::string, std::uint32_t> m = {
      {":strips", kStrips},
      {":typing", kTyping},
      {":negative-preconditions", kNegativePreconditions},
      {":disjunctive-preconditions", kDisjunctivePreconditions},
      {":equality", kEquality},
      {":existential-preconditions", kExistentialPreconditions},
      {":universal-preconditions", kUniversalPreconditions},
      {":quantified-preconditions", kExistentialPreconditions | kUniversalPreconditions},
      {":conditional-effects", kConditionalEffects},
      {":adl", kStrips | kTyping | kNegativePreconditions | kDisjunctivePreconditions | kEquality |
                   kExistentialPreconditions | kUniversalPreconditions | kConditionalEffects},
      {":action-costs", kActionCosts},
  };
  return m;
}

class Parser {
 public:
  Parser(const std::string& text, std::string file, const ParseLimits& limits)
      : file_(std::move(file)), toks_(detail::tokenize(text, file_, limits)) {}

  Domain parse_domain();
  Problem parse_problem(const Domain& d);

 private:
  // ---- token helpers ----
  const Token& peek(int k = 0) const {
    const std::size_t i = pos_ + static_cast<std::size_t>(k);
    return i < toks_.size() ? toks_[i] : toks_.back();
  }
  const Token& next() {
    const Token& t = toks_[pos_];
    if (pos_ + 1 < toks_.size()) ++pos_;
    return t;
  }
  SourceLocation loc(const Token& t) const { return {file_, t.line, t.column}; }
  [[noreturn]] void fail(const Token& at, const std::string& expected) const {
    throw ParseError(loc(at), "expected " + expected + ", found " + detail::describe(at), expected,
                     detail::describe(at));
  }
  [[noreturn]] void fail_msg(const Token& at, const std::string& msg) const {
    throw ParseError(loc(at), msg, "", detail::describe(at));
  }
  void expect(K k, const std::string& what) {
    if (peek().kind != k) fail(peek(), what);
    next();
  }
  std::string expect_symbol(const std::string& what) {
    if (peek().kind != K::kSymbol) fail(peek(), what);
    return next().text;
  }
  bool at_close() const { return peek().kind == K::kRParen; }
  // The value of a number token; out-of-range values are a ParseError, not std::out_of_range.
  double number_value(const Token& t) const {
    errno = 0;
    const double v = std::strtod(t.text.c_str(), nullptr);
    if (errno == ERANGE || !std::isfinite(v)) fail_msg(t, "number '" + t.text + "' is out of range");
    return v;
  }
  // Skips a balanced s-expression (used nowhere silently: only after an error check).
  void expect_keyword(const std::string& kw) {
    if (peek().kind != K::kSymbol || peek().text != kw) fail(peek(), "'" + kw + "'");
    next();
  }

  // ---- shared pieces ----
  struct RawTyped {
    std::string name;
    SourceLocation loc;
    std::vector<std::string> type_names;  // empty = object
    SourceLocation type_loc;
  };
  // name* [- type] ... up to ')'. `variables`: entries must be ?vars, else names.
  std::vector<RawTyped> parse_typed_list(bool variables, bool allow_number_type = false);
  std::vector<int> resolve_types(const RawTyped& r) const;
  void parse_requirements(std::uint32_t& req);

  // ---- domain ----
  void parse_types();
  void parse_constants();
  void parse_predicates();
  void parse_functions();
  void parse_action();
  // ---- problem sections ----
  void parse_problem_header(Problem& p);
  void parse_domain_name(Problem& p);
  void parse_objects(Problem& p);
  void parse_init(Problem& p);
  FunctionValue parse_init_function_value();
  void parse_metric(Problem& p);
  Formula parse_gd(std::vector<TypedName>& slots);
  Effect parse_effect(std::vector<TypedName>& slots);
  Atom parse_atom_body(const Token& head, std::vector<TypedName>& slots, bool ground_only);
  Term parse_term(std::vector<TypedName>& slots, bool ground_only);
  std::vector<int> push_quantified(std::vector<TypedName>& slots);
  CostExpr parse_cost_expr(std::vector<TypedName>& slots);

  int lookup_object(const Token& t) const;

  std::string file_;
  std::vector<Token> toks_;
  std::size_t pos_ = 0;
  Domain d_;
  const Domain* dom_ = nullptr;  // the domain in use (d_ while parsing a domain)
  Problem* prob_ = nullptr;      // set while parsing a problem
  // Variable scope: name -> stack of slots (innermost last).
  std::unordered_map<std::string, std::vector<int>> scope_;
};

std::vector<Parser::RawTyped> Parser::parse_typed_list(bool variables, bool allow_number_type) {
  std::vector<RawTyped> out;
  std::size_t untyped_from = 0;
  while (!at_close()) {
    const Token& t = peek();
    if (t.kind == K::kSymbol && t.text == "-") {
      const Token dash = next();
      if (out.size() == untyped_from) fail_msg(dash, "'-' without names before it");
      std::vector<std::string> types;
      const SourceLocation tloc = loc(peek());
      if (peek().kind == K::kLParen) {
        next();
        expect_keyword("either");
        while (!at_close()) types.push_back(expect_symbol("a type name"));
        if (types.empty()) fail(peek(), "a type name after 'either'");
        next();
      } else {
        types.push_back(expect_symbol("a type name after '-'"));
      }
      if (!allow_number_type) {
        for (const auto& tn : types) {
          if (tn == "number") throw ParseError(tloc, "type 'number' is only allowed for functions");
        }
      }
      for (std::size_t i = untyped_from; i < out.size(); ++i) {
        out[i].type_names = types;
        out[i].type_loc = tloc;
      }
      untyped_from = out.size();
      continue;
    }
    if (variables) {
      if (t.kind != K::kVariable) fail(t, "a variable such as ?x");
    } else if (t.kind != K::kSymbol) {
      fail(t, "a name");
    }
    out.push_back({t.text, loc(t), {}, {}});
    next();
  }
  return out;
}

std::vector<int> Parser::resolve_types(const RawTyped& r) const {
  if (r.type_names.empty()) return {0};
  std::vector<int> out;
  for (const auto& tn : r.type_names) {
    const int t = dom_->find_type(tn);
    if (t < 0) throw ParseError(r.type_loc, "unknown type '" + tn + "'", "a declared type", "'" + tn + "'");
    out.push_back(t);
  }
  return out;
}

void Parser::parse_requirements(std::uint32_t& req) {
  const auto& sup = supported_requirements();
  while (!at_close()) {
    const Token& t = peek();
    if (t.kind != K::kSymbol || t.text.empty() || t.text[0] != ':') fail(t, "a requirement such as :strips");
    auto it = sup.find(t.text);
    if (it == sup.end()) {
      throw ParseError(loc(t), "unsupported requirement '" + t.text + "'", "one of :strips :typing ... :action-costs",
                       "'" + t.text + "'");
    }
    req |= it->second;
    next();
  }
  next();
}

// ---------------------------------------------------------------- domain

Domain Parser::parse_domain() {
  dom_ = &d_;
  d_.file = file_;
  d_.types.push_back({"object", {}});
  if (peek().kind == K::kEnd) fail(peek(), "'(define (domain NAME) ...)'");
  expect(K::kLParen, "'(' to start '(define (domain NAME) ...)'");
  expect_keyword("define");
  expect(K::kLParen, "'(' before 'domain'");
  if (peek().kind == K::kSymbol && peek().text == "problem") {
    fail_msg(peek(), "this is a problem file, but a domain was expected");
  }
  expect_keyword("domain");
  d_.name = expect_symbol("the domain name");
  expect(K::kRParen, "')' after the domain name");
  int last_order = 0;
  auto order_check = [&](const Token& t, int order) {
    if (order < last_order) fail_msg(t, "section '" + t.text + "' is out of order (PDDL order: :requirements :types :constants :predicates :functions, then actions)");
    last_order = order;
  };
  while (peek().kind == K::kLParen) {
    next();
    const Token& kw = peek();
    if (kw.kind != K::kSymbol) fail(kw, "a section keyword such as :predicates or :action");
    const std::string k = kw.text;
    if (k == ":requirements") {
      order_check(kw, 1);
      next();
      parse_requirements(d_.requirements);
    } else if (k == ":types") {
      order_check(kw, 2);
      next();
      parse_types();
    } else if (k == ":constants") {
      order_check(kw, 3);
      next();
      parse_constants();
    } else if (k == ":predicates") {
      order_check(kw, 4);
      next();
      parse_predicates();
    } else if (k == ":functions") {
      order_check(kw, 5);
      next();
      parse_functions();
    } else if (k == ":action") {
      last_order = 6;
      next();
      parse_action();
    } else if (k == ":durative-action") {
      fail_msg(kw, "unsupported construct ':durative-action' (temporal planning is not supported)");
    } else if (k == ":derived") {
      fail_msg(kw, "unsupported construct ':derived' (derived predicates are not supported)");
    } else if (k == ":process" || k == ":event" || k == ":constraints") {
      fail_msg(kw, "unsupported construct '" + k + "'");
    } else {
      fail(kw, "a domain section (:requirements :types :constants :predicates :functions :action)");
    }
  }
  expect(K::kRParen, "')' closing the domain definition");
  if (peek().kind != K::kEnd) fail(peek(), "end of input after the domain definition");
  return std::move(d_);
}

void Parser::parse_types() {
  const auto raw = parse_typed_list(false);
  next();
  // Declare every name first so that parents may be declared later in the list.
  auto declare = [&](const std::string& n, const SourceLocation& l, bool explicit_decl) {
    int t = d_.find_type(n);
    if (t >= 0) {
      if (explicit_decl && n != "object" && !d_.types[t].parents.empty()) {
        throw ParseError(l, "duplicate type '" + n + "'", "", "'" + n + "'");
      }
      return t;
    }
    d_.types.push_back({n, {}});
    return static_cast<int>(d_.types.size()) - 1;
  };
  for (const auto& r : raw) {
    if (r.name == "object") continue;
    const int t = declare(r.name, r.loc, true);
    std::vector<int> parents;
    if (r.type_names.empty()) {
      parents.push_back(0);
    } else {
      for (const auto& p : r.type_names) parents.push_back(declare(p, r.type_loc, false));
    }
    for (int p : parents) {
      if (p == t || d_.is_subtype(p, t)) throw ParseError(r.type_loc, "type '" + r.name + "' would be its own ancestor");
    }
    d_.types[t].parents = parents;
  }
  for (auto& ty : d_.types) {
    if (ty.name != "object" && ty.parents.empty()) ty.parents.push_back(0);
  }
}

void Parser::parse_constants() {
  const auto raw = parse_typed_list(false);
  next();
  for (const auto& r : raw) {
    for (const auto& c : d_.constants) {
      if (c.name == r.name) throw ParseError(r.loc, "duplicate constant '" + r.name + "'", "", "'" + r.name + "'");
    }
    d_.constants.push_back({r.name, resolve_types(r), r.loc});
  }
}

void Parser::parse_predicates() {
  while (!at_close()) {
    expect(K::kLParen, "'(' starting a predicate declaration");
    const Token& nt = peek();
    const std::string name = expect_symbol("a predicate name");
    if (name[0] == ':') fail(nt, "a predicate name");  // usually a missing ')' before a section
    if (name == "=") fail_msg(nt, "'=' is built in and cannot be declared");
    if (d_.find_predicate(name) >= 0) {
      throw ParseError(loc(nt), "duplicate predicate '" + name + "'", "", "'" + name + "'");
    }
    Signature s{name, {}, loc(nt)};
    for (const auto& r : parse_typed_list(true)) s.params.push_back({r.name, resolve_types(r), r.loc});
    next();
    d_.predicates.push_back(std::move(s));
  }
  next();
}

void Parser::parse_functions() {
  std::vector<Signature> pending;
  while (!at_close()) {
    if (peek().kind == K::kSymbol && peek().text == "-") {
      const Token dash = next();
      if (pending.empty()) fail_msg(dash, "'-' without a function before it");
      const Token& ty = peek();
      const std::string t = expect_symbol("'number' after '-'");
      if (t != "number") {
        fail_msg(ty, "unsupported function type '" + t + "' (only number-valued functions are supported)");
      }
      for (auto& s : pending) d_.functions.push_back(std::move(s));
      pending.clear();
      continue;
    }
    expect(K::kLParen, "'(' starting a function declaration");
    const Token& nt = peek();
    const std::string name = expect_symbol("a function name");
    if (d_.find_function(name) >= 0) {
      throw ParseError(loc(nt), "duplicate function '" + name + "'", "", "'" + name + "'");
    }
    Signature s{name, {}, loc(nt)};
    for (const auto& r : parse_typed_list(true)) s.params.push_back({r.name, resolve_types(r), r.loc});
    next();
    pending.push_back(std::move(s));
  }
  next();
  for (auto& s : pending) d_.functions.push_back(std::move(s));
  d_.total_cost_function = d_.find_function("total-cost");
  if (d_.total_cost_function >= 0 && !d_.functions[d_.total_cost_function].params.empty()) {
    throw ParseError(d_.functions[d_.total_cost_function].loc, "total-cost must take no arguments");
  }
}

std::vector<int> Parser::push_quantified(std::vector<TypedName>& slots) {
  expect(K::kLParen, "'(' starting the quantified variables");
  std::vector<int> vars;
  for (const auto& r : parse_typed_list(true)) {
    const int slot = static_cast<int>(slots.size());
    slots.push_back({r.name, resolve_types(r), r.loc});
    scope_[r.name].push_back(slot);
    vars.push_back(slot);
  }
  next();
  return vars;
}

int Parser::lookup_object(const Token& t) const {
  if (prob_ != nullptr) return prob_->find_object(t.text);
  for (std::size_t i = 0; i < dom_->constants.size(); ++i) {
    if (dom_->constants[i].name == t.text) return static_cast<int>(i);
  }
  return -1;
}

Term Parser::parse_term(std::vector<TypedName>& slots, bool ground_only) {
  (void)slots;
  const Token& t = peek();
  if (t.kind == K::kVariable) {
    if (ground_only) fail_msg(t, "variable '" + t.text + "' is not allowed here (ground atoms only)");
    auto it = scope_.find(t.text);
    if (it == scope_.end() || it->second.empty()) {
      fail_msg(t, "undefined variable '" + t.text + "'");
    }
    next();
    return Term::variable(it->second.back());
  }
  if (t.kind == K::kSymbol || t.kind == K::kNumber) {
    const int o = lookup_object(t);
    if (o < 0) {
      fail_msg(t, std::string(prob_ ? "undeclared object '" : "undeclared constant '") + t.text + "'");
    }
    next();
    return Term::object(o);
  }
  if (t.kind == K::kLParen) fail_msg(t, "nested terms (function symbols) are not supported");
  fail(t, "a term (a ?variable or an object name)");
}

Atom Parser::parse_atom_body(const Token& head, std::vector<TypedName>& slots, bool ground_only) {
  if (head.text[0] == ':') fail(head, "a predicate name");  // usually a missing ')' before a section
  const int p = dom_->find_predicate(head.text);
  if (p < 0) {
    if (dom_->find_function(head.text) >= 0) {
      fail_msg(head, "'" + head.text + "' is a function, not a predicate (numeric fluents are not supported)");
    }
    fail_msg(head, "undefined predicate '" + head.text + "'");
  }
  Atom a;
  a.predicate = p;
  std::vector<SourceLocation> arg_locs;
  while (!at_close()) {
    arg_locs.push_back(loc(peek()));
    a.args.push_back(parse_term(slots, ground_only));
  }
  const std::size_t want = dom_->predicates[p].params.size();
  if (a.args.size() != want) {
    throw ParseError(loc(head),
                     "wrong number of arguments for predicate '" + head.text + "': expected " +
                         std::to_string(want) + ", found " + std::to_string(a.args.size()),
                     std::to_string(want) + " arguments", std::to_string(a.args.size()) + " arguments");
  }
  // Objects given directly must fit the declared parameter types.
  for (std::size_t i = 0; i < a.args.size(); ++i) {
    if (a.args[i].is_variable()) continue;
    const int o = a.args[i].index;
    const std::vector<int>& otypes = prob_ ? prob_->objects[o].types : dom_->constants[o].types;
    bool ok = false;
    for (int ot : otypes) {
      for (int pt : dom_->predicates[p].params[i].types) ok = ok || dom_->is_subtype(ot, pt);
    }
    if (!ok) {
      const std::string oname = prob_ ? prob_->objects[o].name : dom_->constants[o].name;
      std::string want_types;
      for (int pt : dom_->predicates[p].params[i].types) {
        want_types += (want_types.empty() ? "'" : " or '") + dom_->types[pt].name + "'";
      }
      throw ParseError(arg_locs[i], "argument " + std::to_string(i + 1) + " of '" + head.text + "' ('" + oname +
                                        "') does not have the declared type " + want_types);
    }
  }
  next();  // ')'
  return a;
}

Formula Parser::parse_gd(std::vector<TypedName>& slots) {
  Formula f;
  const Token& open = peek();
  f.loc = loc(open);
  expect(K::kLParen, "'(' starting a condition");
  if (at_close()) {  // "()" is the empty conjunction
    next();
    f.kind = Formula::Kind::kTrue;
    return f;
  }
  const Token head = peek();
  if (head.kind != K::kSymbol) fail(head, "a predicate name or a connective (and, or, not, imply, exists, forall)");
  next();
  const std::string& h = head.text;
  if (h == "and" || h == "or") {
    f.kind = h == "and" ? Formula::Kind::kAnd : Formula::Kind::kOr;
    while (!at_close()) f.children.push_back(parse_gd(slots));
    next();
  } else if (h == "not") {
    f.kind = Formula::Kind::kNot;
    f.children.push_back(parse_gd(slots));
    expect(K::kRParen, "')' closing 'not' (it takes one condition)");
  } else if (h == "imply") {
    f.kind = Formula::Kind::kImply;
    f.children.push_back(parse_gd(slots));
    f.children.push_back(parse_gd(slots));
    expect(K::kRParen, "')' closing 'imply' (it takes two conditions)");
  } else if (h == "exists" || h == "forall") {
    f.kind = h == "exists" ? Formula::Kind::kExists : Formula::Kind::kForall;
    f.vars = push_quantified(slots);
    f.children.push_back(parse_gd(slots));
    for (int v : f.vars) scope_[slots[v].name].pop_back();
    expect(K::kRParen, "')' closing '" + h + "'");
  } else if (h == "=") {
    f.kind = Formula::Kind::kEquals;
    f.atom.predicate = -1;
    f.atom.args.push_back(parse_term(slots, false));
    f.atom.args.push_back(parse_term(slots, false));
    expect(K::kRParen, "')' closing '=' (it takes two terms)");
  } else if (h == "<" || h == ">" || h == "<=" || h == ">=") {
    fail_msg(head, "unsupported construct: numeric comparison '" + h + "' (numeric fluents are not supported)");
  } else if (h == "preference") {
    fail_msg(head, "unsupported construct 'preference'");
  } else if (h.size() > 0 && h[0] == ':') {
    fail(head, "a condition");
  } else {
    f.kind = Formula::Kind::kAtom;
    f.atom = parse_atom_body(head, slots, false);
  }
  return f;
}

CostExpr Parser::parse_cost_expr(std::vector<TypedName>& slots) {
  CostExpr e;
  const Token& t = peek();
  if (t.kind == K::kNumber) {
    e.kind = CostExpr::Kind::kNumber;
    e.value = number_value(t);
    if (e.value < 0) fail_msg(t, "negative action cost " + t.text);
    next();
    return e;
  }
  if (t.kind != K::kLParen) fail(t, "a number or a function term such as (road-length ?a ?b)");
  next();
  const Token& fn = peek();
  const std::string name = expect_symbol("a function name");
  const int f = dom_->find_function(name);
  if (f < 0) {
    if (name == "+" || name == "-" || name == "*" || name == "/") {
      fail_msg(fn, "unsupported construct: arithmetic '" + name + "' in a cost (numeric fluents are not supported)");
    }
    fail_msg(fn, "undefined function '" + name + "'");
  }
  if (f == dom_->total_cost_function) fail_msg(fn, "total-cost cannot be used as an action cost");
  e.kind = CostExpr::Kind::kFunction;
  e.function = f;
  while (!at_close()) e.args.push_back(parse_term(slots, false));
  if (e.args.size() != dom_->functions[f].params.size()) {
    throw ParseError(loc(fn), "wrong number of arguments for function '" + name + "': expected " +
                                  std::to_string(dom_->functions[f].params.size()) + ", found " +
                                  std::to_string(e.args.size()));
  }
  next();
  return e;
}

Effect Parser::parse_effect(std::vector<TypedName>& slots) {
  Effect e;
  const Token& open = peek();
  e.loc = loc(open);
  expect(K::kLParen, "'(' starting an effect");
  if (at_close()) {
    next();
    e.kind = Effect::Kind::kAnd;
    return e;
  }
  const Token head = peek();
  if (head.kind != K::kSymbol) fail(head, "a predicate name or an effect keyword (and, not, forall, when, increase)");
  next();
  const std::string& h = head.text;
  if (h == "and") {
    e.kind = Effect::Kind::kAnd;
    while (!at_close()) e.children.push_back(parse_effect(slots));
    next();
  } else if (h == "not") {
    e.kind = Effect::Kind::kDelete;
    expect(K::kLParen, "'(' starting the deleted atom");
    const Token ah = peek();
    if (ah.kind != K::kSymbol) fail(ah, "a predicate name");
    next();
    e.atom = parse_atom_body(ah, slots, false);
    expect(K::kRParen, "')' closing 'not'");
  } else if (h == "forall") {
    e.kind = Effect::Kind::kForall;
    e.vars = push_quantified(slots);
    e.children.push_back(parse_effect(slots));
    for (int v : e.vars) scope_[slots[v].name].pop_back();
    expect(K::kRParen, "')' closing 'forall'");
  } else if (h == "when") {
    e.kind = Effect::Kind::kWhen;
    e.condition = parse_gd(slots);
    e.children.push_back(parse_effect(slots));
    expect(K::kRParen, "')' closing 'when'");
  } else if (h == "increase") {
    e.kind = Effect::Kind::kIncrease;
    const Token& open2 = peek();
    expect(K::kLParen, "'(total-cost)'");
    const Token& fn = peek();
    const std::string name = expect_symbol("'total-cost'");
    if (name != "total-cost" || dom_->total_cost_function < 0) {
      fail_msg(fn, "unsupported construct: 'increase' of '" + name +
                       "' (only (increase (total-cost) ...) of a declared total-cost is supported)");
    }
    (void)open2;
    expect(K::kRParen, "')' after 'total-cost'");
    e.cost = parse_cost_expr(slots);
    expect(K::kRParen, "')' closing 'increase'");
  } else if (h == "decrease" || h == "assign" || h == "scale-up" || h == "scale-down") {
    fail_msg(head, "unsupported construct '" + h + "' (numeric fluents are not supported)");
  } else {
    e.kind = Effect::Kind::kAdd;
    e.atom = parse_atom_body(head, slots, false);
  }
  return e;
}

void Parser::parse_action() {
  Action a;
  const Token& nt = peek();
  a.loc = loc(nt);
  a.name = expect_symbol("the action name");
  if (d_.find_action(a.name) >= 0) throw ParseError(loc(nt), "duplicate action '" + a.name + "'", "", "'" + a.name + "'");
  scope_.clear();
  bool have_params = false, have_pre = false, have_eff = false;
  a.effect.kind = Effect::Kind::kAnd;
  while (!at_close()) {
    const Token& kw = peek();
    if (kw.kind != K::kSymbol) fail(kw, "':parameters', ':precondition' or ':effect'");
    if (kw.text == ":parameters") {
      if (have_params) fail_msg(kw, "duplicate ':parameters'");
      have_params = true;
      next();
      expect(K::kLParen, "'(' starting the parameter list");
      for (const auto& r : parse_typed_list(true)) {
        for (const auto& v : a.variables) {
          if (v.name == r.name) throw ParseError(r.loc, "duplicate parameter '" + r.name + "'", "", "'" + r.name + "'");
        }
        scope_[r.name].push_back(static_cast<int>(a.variables.size()));
        a.variables.push_back({r.name, resolve_types(r), r.loc});
      }
      next();
      a.num_params = static_cast<int>(a.variables.size());
    } else if (kw.text == ":precondition") {
      if (have_pre) fail_msg(kw, "duplicate ':precondition'");
      have_pre = true;
      next();
      a.precondition = parse_gd(a.variables);
    } else if (kw.text == ":effect") {
      if (have_eff) fail_msg(kw, "duplicate ':effect'");
      have_eff = true;
      next();
      a.effect = parse_effect(a.variables);
    } else if (kw.text == ":duration" || kw.text == ":condition") {
      fail_msg(kw, "unsupported construct '" + kw.text + "' (durative actions are not supported)");
    } else {
      fail(kw, "':parameters', ':precondition' or ':effect'");
    }
  }
  next();
  d_.actions.push_back(std::move(a));
}

// ---------------------------------------------------------------- problem

Problem Parser::parse_problem(const Domain& d) {
  dom_ = &d;
  Problem p;
  prob_ = &p;
  p.file = file_;
  for (const auto& c : d.constants) p.objects.push_back(c);
  parse_problem_header(p);
  bool have_goal = false, have_init = false;
  while (peek().kind == K::kLParen) {
    next();
    const Token& kw = peek();
    if (kw.kind != K::kSymbol) fail(kw, "a problem section keyword");
    const std::string k = kw.text;
    next();
    if (k == ":domain") {
      parse_domain_name(p);
    } else if (k == ":requirements") {
      std::uint32_t r = 0;
      parse_requirements(r);
    } else if (k == ":objects") {
      parse_objects(p);
    } else if (k == ":init") {
      have_init = true;
      parse_init(p);
    } else if (k == ":goal") {
      if (have_goal) fail_msg(kw, "duplicate ':goal'");
      have_goal = true;
      scope_.clear();
      p.goal = parse_gd(p.goal_variables);
      expect(K::kRParen, "')' closing ':goal'");
    } else if (k == ":metric") {
      parse_metric(p);
    } else if (k == ":constraints" || k == ":length") {
      fail_msg(kw, "unsupported construct '" + k + "'");
    } else {
      fail(kw, "a problem section (:domain :requirements :objects :init :goal :metric)");
    }
  }
  const SourceLocation close_loc = loc(peek());
  expect(K::kRParen, "')' closing the problem definition");
  if (peek().kind != K::kEnd) fail(peek(), "end of input after the problem definition");
  if (!have_init) throw ParseError(close_loc, "problem has no ':init' section");
  if (!have_goal) throw ParseError(close_loc, "problem has no ':goal' section");
  prob_ = nullptr;
  return p;
}

// '(define (problem NAME)', saying so when the file is a domain instead.
void Parser::parse_problem_header(Problem& p) {
  if (peek().kind == K::kEnd) fail(peek(), "'(define (problem NAME) ...)'");
  expect(K::kLParen, "'(' to start '(define (problem NAME) ...)'");
  expect_keyword("define");
  expect(K::kLParen, "'(' before 'problem'");
  if (peek().kind == K::kSymbol && peek().text == "domain") {
    fail_msg(peek(), "this is a domain file, but a problem was expected");
  }
  expect_keyword("problem");
  p.name = expect_symbol("the problem name");
  expect(K::kRParen, "')' after the problem name");
}

// ':domain NAME)', which must name the domain given.
void Parser::parse_domain_name(Problem& p) {
  const Token& dn = peek();
  p.domain_name = expect_symbol("the domain name");
  if (p.domain_name != dom_->name) {
    fail_msg(dn, "problem is for domain '" + p.domain_name + "' but the domain is '" + dom_->name + "'");
  }
  expect(K::kRParen, "')' after the domain name");
}

void Parser::parse_objects(Problem& p) {
  for (const auto& r : parse_typed_list(false)) {
    if (p.find_object(r.name) >= 0) {
      throw ParseError(r.loc, "duplicate object '" + r.name + "'", "", "'" + r.name + "'");
    }
    p.objects.push_back({r.name, resolve_types(r), r.loc});
  }
  next();
}

// The initial facts and function values, a fact listed twice kept once.
void Parser::parse_init(Problem& p) {
  std::vector<TypedName> none;
  std::set<std::pair<int, std::vector<int>>> seen;
  while (!at_close()) {
    expect(K::kLParen, "'(' starting an initial fact");
    const Token head = peek();
    if (head.kind != K::kSymbol) fail(head, "a predicate name or '='");
    next();
    if (head.text == "=") {
      p.init_functions.push_back(parse_init_function_value());
    } else if (head.text == "not") {
      fail_msg(head, "negative initial facts are not needed (closed world): remove the 'not'");
    } else if (head.text == "at" && peek().kind == K::kNumber) {
      fail_msg(head, "unsupported construct: timed initial literal");
    } else {
      Atom a = parse_atom_body(head, none, true);
      GroundAtom g{a.predicate, {}};
      for (const auto& t : a.args) g.args.push_back(t.index);
      if (seen.insert({g.predicate, g.args}).second) p.init.push_back(std::move(g));
    }
  }
  next();
}

// '(FUNCTION ARGS...) NUMBER)' after an initial '(= '.
FunctionValue Parser::parse_init_function_value() {
  const Domain& d = *dom_;
  std::vector<TypedName> none;
  expect(K::kLParen, "'(' starting a function term");
  const Token& fn = peek();
  const std::string name = expect_symbol("a function name");
  const int f = d.find_function(name);
  if (f < 0) fail_msg(fn, "undefined function '" + name + "'");
  FunctionValue fv;
  fv.function = f;
  while (!at_close()) fv.args.push_back(parse_term(none, true).index);
  if (fv.args.size() != d.functions[f].params.size()) {
    throw ParseError(loc(fn), "wrong number of arguments for function '" + name + "': expected " +
                                  std::to_string(d.functions[f].params.size()) + ", found " +
                                  std::to_string(fv.args.size()));
  }
  next();
  const Token& num = peek();
  if (num.kind != K::kNumber) fail(num, "a number");
  fv.value = number_value(num);
  next();
  expect(K::kRParen, "')' closing '='");
  return fv;
}

// 'minimize (total-cost))', the only metric supported.
void Parser::parse_metric(Problem& p) {
  const Token& dir = peek();
  const std::string m = expect_symbol("'minimize'");
  if (m != "minimize") fail_msg(dir, "unsupported metric '" + m + "' (only minimize (total-cost))");
  expect(K::kLParen, "'(total-cost)'");
  const Token& fn = peek();
  const std::string name = expect_symbol("'total-cost'");
  if (name != "total-cost" || dom_->total_cost_function < 0) {
    fail_msg(fn, "unsupported metric '" + name + "' (only minimize (total-cost) of a declared total-cost)");
  }
  expect(K::kRParen, "')' after 'total-cost'");
  expect(K::kRParen, "')' closing ':metric'");
  p.minimize_total_cost = true;
}

}  // namespace

Domain parse_domain_string(const std::string& text, const std::string& source_name, const ParseLimits& limits) {
  if (text.size() > limits.max_file_bytes) {
    throw ParseError({source_name, 0, 0}, "input is over the limit of " + std::to_string(limits.max_file_bytes) + " bytes");
  }
  Parser p(text, source_name, limits);
  return p.parse_domain();
}

Domain parse_domain_file(const std::string& path, const ParseLimits& limits) {
  return parse_domain_string(read_text_file(path, limits.max_file_bytes), path, limits);
}

Problem parse_problem_string(const Domain& domain, const std::string& text, const std::string& source_name,
                             const ParseLimits& limits) {
  if (text.size() > limits.max_file_bytes) {
    throw ParseError({source_name, 0, 0}, "input is over the limit of " + std::to_string(limits.max_file_bytes) + " bytes");
  }
  Parser p(text, source_name, limits);
  return p.parse_problem(domain);
}

Problem parse_problem_file(const Domain& domain, const std::string& path, const ParseLimits& limits) {
  return parse_problem_string(domain, read_text_file(path, limits.max_file_bytes), path, limits);
}

}  // namespace ctamp::pddl
