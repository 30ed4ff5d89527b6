// Markup for the job page and the JUnit XML: every string that reaches the page from outside the program (a
// timeline's path, a log line, a reason from the journal, a file name) goes through one of these, so that no
// text can become markup or leave an attribute.
#pragma once

#include <string>

namespace bulbfarm::markup {

// Text and attribute values alike: & < > " ' become entities; control characters other than tab and
// newline (which no page needs, and which a corrupt log can hold) become U+FFFD. Invalid UTF-8 is passed
// through byte by byte; the page declares UTF-8, so a browser shows U+FFFD for it, never markup.
std::string escape(const std::string& text);

// A relative or absolute file path as a URL path: every byte outside A-Z a-z 0-9 - . _ ~ / is
// percent-encoded ('#', '?', '%', quotes, spaces, '<'), so a file name never becomes a fragment, a query
// or an attribute's end. The result still needs escape() inside an attribute (it holds none of & < > " ').
std::string url_path(const std::string& path);

// "1.23" with up to `digits` significant digits, no exponent for ordinary magnitudes.
std::string number(double v, int digits = 3);

}  // namespace bulbfarm::markup
