// File: envs/mujoco/internal/mjcf_edit.h
//
// Minimal text edits of an MJCF document: read or set one attribute of the element identified
// by its tag and `name` attribute. Used to regenerate a model for a context whose change must
// go through MuJoCo's compiler (a geom's size, from which the compiler derives the inertia).
// It is not a general XML parser: it handles the documents in this directory (elements with
// quoted attributes, comments), not CDATA sections or '>' inside attribute values.
#ifndef CTXRL_ENVS_MUJOCO_INTERNAL_MJCF_EDIT_H_
#define CTXRL_ENVS_MUJOCO_INTERNAL_MJCF_EDIT_H_

#include <algorithm>
#include <array>
#include <cstddef>
#include <initializer_list>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace ctxrl::envs::mujoco::internal {

// The value of `attribute` on the element <tag name="name" ...>. NotFound if there is no such
// element or it lacks the attribute; InvalidArgument if several elements match or the element's
// text is malformed.
absl::StatusOr<std::string> GetMjcfAttribute(absl::string_view xml, absl::string_view tag,
                                             absl::string_view name, absl::string_view attribute);

// The value of `attribute` on <tag name="name" ...> read as exactly `count` numbers separated by
// white space ("0.1 0 -0.13"). The errors of GetMjcfAttribute, and InvalidArgument naming the
// element, the attribute and its text if that is not `count` numbers.
absl::StatusOr<std::vector<double>> GetMjcfNumbers(absl::string_view xml, absl::string_view tag,
                                                   absl::string_view name,
                                                   absl::string_view attribute, size_t count);

// GetMjcfNumbers as a fixed-size array, for attributes of a known arity (pos 3, fromto 6).
template <size_t N>
absl::StatusOr<std::array<double, N>> GetMjcfArray(absl::string_view xml, absl::string_view tag,
                                                   absl::string_view name,
                                                   absl::string_view attribute) {
  absl::StatusOr<std::vector<double>> values = GetMjcfNumbers(xml, tag, name, attribute, N);
  if (!values.ok()) return values.status();
  std::array<double, N> array{};
  std::copy(values->begin(), values->end(), array.begin());
  return array;
}

// `xml` with `attribute` of the element <tag name="name" ...> set to `value` (replaced if
// present, appended to the element's attributes otherwise). NotFound / InvalidArgument as
// GetMjcfAttribute for the element. REQUIRES: `value` contains no quote character.
absl::StatusOr<std::string> SetMjcfAttribute(absl::string_view xml, absl::string_view tag,
                                             absl::string_view name, absl::string_view attribute,
                                             absl::string_view value);

// Formats `values` as an MJCF number list ("0 0 1.25"), each with 17 significant digits so
// the value is reproduced exactly.
std::string MjcfNumbers(std::initializer_list<double> values);

}  // namespace ctxrl::envs::mujoco::internal

#endif  // CTXRL_ENVS_MUJOCO_INTERNAL_MJCF_EDIT_H_
