#pragma once
/// Reading PDDL domain and problem files into the lifted AST.
///
/// Supported: :strips :typing :negative-preconditions :disjunctive-preconditions
/// :equality :existential-preconditions :universal-preconditions
/// :quantified-preconditions :conditional-effects :adl :action-costs, constants,
/// type hierarchies, `either` types and `;` comments. Anything else (durative
/// actions, numeric fluents, derived predicates, ...) is refused with a
/// ParseError naming the construct and its location.

#include <string>

#include "ctamp/pddl/ast.hpp"

namespace ctamp::pddl {

/// Parses a domain from a file. Throws ParseError (also when the file cannot be read).
Domain parse_domain_file(const std::string& path, const ParseLimits& limits = {});
/// Parses a domain from text; `source_name` is used in error locations.
Domain parse_domain_string(const std::string& text, const std::string& source_name = "<string>",
                           const ParseLimits& limits = {});

/// Parses a problem of `domain` from a file. Throws ParseError.
Problem parse_problem_file(const Domain& domain, const std::string& path, const ParseLimits& limits = {});
/// Parses a problem of `domain` from text.
Problem parse_problem_string(const Domain& domain, const std::string& text,
                             const std::string& source_name = "<string>", const ParseLimits& limits = {});

/// Reads a file whole, throwing ParseError (location = the path, line 0) if it
/// cannot be opened or is larger than `max_bytes`.
std::string read_text_file(const std::string& path, std::size_t max_bytes);

}  // namespace ctamp::pddl
