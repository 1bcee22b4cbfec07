#pragma once
// LaTeX from the plain strings of a Report (labels, notes, titles) and the layout of long formulas.
// Solvers write notes in ASCII mathematics ("alpha >= ||dg/dq||", "pinv(J_e) v_e"); these functions
// turn them into LaTeX that compiles with amsmath alone: prose stays text, formulas become mathematics
// (>= -> \geq, ||x|| -> \lVert x\rVert, pinv(J) -> J^{\#}, alpha -> \alpha, qdot -> \dot{q}, q2 -> q_{2}),
// and no character that is special in text mode (> < | _ ^ # % & ~ \ { } $) reaches text unescaped.
#include <string>
#include <vector>

#include "robosolve/io/report.hpp"

namespace robosolve::io {

/// A complete document (article, amsmath) of the reports' LaTeX, titled with the case name when there is one.
std::string toLatexDocument(const std::vector<Report>& reports, const PrintOptions& opt);

/// The pieces of such a document, for output that streams case by case: the preamble with its title (LaTeX),
/// one starred section per case (its heading: the case name as LaTeX), the end.
std::string latexDocumentBegin(const std::string& titleTex);
std::string latexDocumentHeading(const Report& r);
std::string latexDocumentSection(const Report& r, const PrintOptions& opt);
std::string latexDocumentEnd();

/// Text-mode LaTeX of a mixed note: words as text, formulas in $...$.
std::string latexProse(const std::string& ascii);

/// Text-mode LaTeX of a text value: as latexProse, but a lone keyword (a case's option value, `pinv`) in
/// typewriter type rather than as a product of italic letters.
std::string latexValueText(const std::string& text);

/// Math-mode LaTeX of a mixed label: formulas as they are, words in \text{...}.
std::string latexMath(const std::string& ascii);

/// Estimated width in points of a math-mode formula typeset in a 10 pt display (an upper estimate:
/// italic letters 5.5 pt, sub- and superscripts at 70 %, binary operators with their spaces 12 pt).
double latexWidth(const std::string& tex);

/// A formula cut where it may be broken over lines: before the " + " and " - " of a sum (at any depth
/// of plain parentheses, never inside braces or \left...\right); the pieces concatenate to `tex`.
/// `depth` gives each piece's parenthesis depth at its cut (0: a top-level term).
std::vector<std::string> latexTerms(const std::string& tex, std::vector<int>* depth = nullptr);

/// The pieces grouped into lines no wider than `width` pt (each at least one piece); a line that starts
/// with an operator gets "{}" in front so that its + or - keeps the spacing of a binary operator.
std::vector<std::string> latexLines(const std::string& tex, double width);

}  // namespace robosolve::io
