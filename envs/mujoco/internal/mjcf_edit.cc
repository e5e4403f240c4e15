#include "envs/mujoco/internal/mjcf_edit.h"

#include <cctype>
#include <initializer_list>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "base/check.h"

namespace ctxrl::envs::mujoco::internal {
namespace {

struct Attribute {
  absl::string_view name;
  size_t value_begin = 0;  // offsets into the document
  size_t value_end = 0;
};

// One start tag: [begin, end) spans "<tag ...>" (end is one past '>'); `attrs_end` is where a
// new attribute can be inserted (before "/>" or ">").
struct Element {
  size_t begin = 0;
  size_t end = 0;
  size_t attrs_end = 0;
  std::vector<Attribute> attributes;
};

bool IsSpace(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

// Parses the attributes of the start tag at `begin` (xml[begin] == '<').
absl::StatusOr<Element> ParseElement(absl::string_view xml, size_t begin, size_t name_end) {
  Element element;
  element.begin = begin;
  size_t i = name_end;
  while (true) {
    while (i < xml.size() && IsSpace(xml[i])) ++i;
    if (i >= xml.size()) break;
    if (xml[i] == '>' || (xml[i] == '/' && i + 1 < xml.size() && xml[i + 1] == '>')) {
      element.attrs_end = i;
      element.end = xml.find('>', i) + 1;
      return element;
    }
    const size_t name_begin = i;
    while (i < xml.size() && xml[i] != '=' && !IsSpace(xml[i]) && xml[i] != '>') ++i;
    Attribute attribute;
    attribute.name = xml.substr(name_begin, i - name_begin);
    while (i < xml.size() && IsSpace(xml[i])) ++i;
    if (i >= xml.size() || xml[i] != '=') break;
    ++i;
    while (i < xml.size() && IsSpace(xml[i])) ++i;
    if (i >= xml.size() || (xml[i] != '"' && xml[i] != '\'')) break;
    const char quote = xml[i];
    attribute.value_begin = i + 1;
    attribute.value_end = xml.find(quote, i + 1);
    if (attribute.value_end == absl::string_view::npos) break;
    element.attributes.push_back(attribute);
    i = attribute.value_end + 1;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("malformed MJCF element at offset ", begin, ": '",
                   xml.substr(begin, std::min<size_t>(60, xml.size() - begin)), "...'"));
}

// The single start tag <tag ... name="name" ...>, skipping comments.
absl::StatusOr<Element> FindElement(absl::string_view xml, absl::string_view tag,
                                    absl::string_view name) {
  std::vector<Element> matches;
  size_t i = 0;
  while ((i = xml.find('<', i)) != absl::string_view::npos) {
    if (xml.substr(i, 4) == "<!--") {
      const size_t close = xml.find("-->", i + 4);
      if (close == absl::string_view::npos) break;
      i = close + 3;
      continue;
    }
    const size_t name_end = i + 1 + tag.size();
    if (xml.substr(i + 1, tag.size()) != tag || name_end >= xml.size() ||
        !(IsSpace(xml[name_end]) || xml[name_end] == '/' || xml[name_end] == '>')) {
      ++i;
      continue;
    }
    absl::StatusOr<Element> element = ParseElement(xml, i, name_end);
    if (!element.ok()) return element.status();
    for (const Attribute& a : element->attributes) {
      if (a.name == "name" && xml.substr(a.value_begin, a.value_end - a.value_begin) == name) {
        matches.push_back(*element);
      }
    }
    i = element->end;
  }
  if (matches.empty()) {
    return absl::NotFoundError(absl::StrCat("MJCF has no <", tag, "> element named '", name, "'"));
  }
  if (matches.size() > 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("MJCF has ", matches.size(), " <", tag, "> elements named '", name, "'"));
  }
  return matches.front();
}

}  // namespace

absl::StatusOr<std::string> GetMjcfAttribute(absl::string_view xml, absl::string_view tag,
                                             absl::string_view name, absl::string_view attribute) {
  absl::StatusOr<Element> element = FindElement(xml, tag, name);
  if (!element.ok()) return element.status();
  for (const Attribute& a : element->attributes) {
    if (a.name == attribute) {
      return std::string(xml.substr(a.value_begin, a.value_end - a.value_begin));
    }
  }
  return absl::NotFoundError(
      absl::StrCat("MJCF <", tag, " name=\"", name, "\"> has no '", attribute, "' attribute"));
}

absl::StatusOr<std::vector<double>> GetMjcfNumbers(absl::string_view xml, absl::string_view tag,
                                                   absl::string_view name,
                                                   absl::string_view attribute, size_t count) {
  absl::StatusOr<std::string> text = GetMjcfAttribute(xml, tag, name, attribute);
  if (!text.ok()) return text.status();
  std::vector<double> values;
  bool numeric = true;
  for (absl::string_view part :
       absl::StrSplit(*text, absl::ByAnyChar(" \t\n\r"), absl::SkipWhitespace())) {
    double v = 0;
    numeric = numeric && absl::SimpleAtod(part, &v);
    values.push_back(v);
  }
  if (!numeric || values.size() != count) {
    return absl::InvalidArgumentError(absl::StrCat("MJCF <", tag, " name=\"", name, "\"> ",
                                                   attribute, "=\"", *text, "\" is not ", count,
                                                   " numbers"));
  }
  return values;
}

absl::StatusOr<std::string> SetMjcfAttribute(absl::string_view xml, absl::string_view tag,
                                             absl::string_view name, absl::string_view attribute,
                                             absl::string_view value) {
  CTXRL_CHECK(value.find('"') == absl::string_view::npos &&
              value.find('\'') == absl::string_view::npos)
      << "MJCF attribute value with a quote: " << value;
  absl::StatusOr<Element> element = FindElement(xml, tag, name);
  if (!element.ok()) return element.status();
  for (const Attribute& a : element->attributes) {
    if (a.name == attribute) {
      return absl::StrCat(xml.substr(0, a.value_begin), value, xml.substr(a.value_end));
    }
  }
  return absl::StrCat(xml.substr(0, element->attrs_end), " ", attribute, "=\"", value, "\"",
                      xml.substr(element->attrs_end));
}

std::string MjcfNumbers(std::initializer_list<double> values) {
  std::vector<std::string> parts;
  for (double v : values) parts.push_back(absl::StrFormat("%.17g", v));
  return absl::StrJoin(parts, " ");
}

}  // namespace ctxrl::envs::mujoco::internal
