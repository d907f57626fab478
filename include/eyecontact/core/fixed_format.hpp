#pragma once
// Fixed-point text for the records and the head datagram: exactly what fmt's "{:.Nf}" writes,
// by integer arithmetic where the rounding is unambiguous (nearly always), by fmt otherwise.

#include <cstddef>
#include <string>

namespace eyecontact {

// Writes `v` with `decimals` (0..9) decimals into out[0..capacity) and returns the length
// written (a text longer than capacity, as of |v| ≥ 10^(capacity − 11), is cut there). trim:
// trailing zeros of the fraction and a bare '.' dropped, and "-0" written "0" (the records'
// compact numbers); otherwise the text of "{:.Nf}" itself ("-0.0000", "nan" and "inf" included).
std::size_t format_fixed(double v, int decimals, char* out, std::size_t capacity, bool trim);
// The same, appended to a string, never cut.
void append_fixed(std::string& out, double v, int decimals, bool trim);

}  // namespace eyecontact
