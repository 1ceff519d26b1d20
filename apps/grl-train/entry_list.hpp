#pragma once
// Compile-time lists of named entries (the networks and the scenarios grl-train runs): an
// entry is a type with a `static constexpr std::string_view name`; a list is looked up by
// name at compile time (entry_named) and at run time (visit_entry calls a function with the
// entry's type). Everything grl-train derives from its lists goes through these two.

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

namespace grl::train {

/// A string literal as a template argument: NetworkEntry<"gat", ...>.
template <std::size_t Size>
struct FixedString {
  char text[Size]{};
  constexpr FixedString(const char (&s)[Size]) {  // NOLINT: implicit, so a literal converts
    for (std::size_t i = 0; i < Size; ++i) text[i] = s[i];
  }
  constexpr std::string_view view() const { return {text, Size - 1}; }
};

template <class... Entries>
struct EntryList {
  static constexpr std::size_t size = sizeof...(Entries);
  static constexpr std::array<std::string_view, size> names{Entries::name...};
  static_assert(size > 0, "an entry list needs at least one entry");

  /// The position of the entry called `name`; size when there is none.
  static constexpr std::size_t index_of(std::string_view name) {
    for (std::size_t i = 0; i < size; ++i)
      if (names[i] == name) return i;
    return size;
  }
  template <std::size_t I>
  using at = std::tuple_element_t<I, std::tuple<Entries...>>;
};

namespace detail {
template <class List>
constexpr bool names_unique() {
  for (std::size_t i = 0; i < List::size; ++i)
    for (std::size_t j = i + 1; j < List::size; ++j)
      if (List::names[i] == List::names[j]) return false;
  return true;
}

template <class List, std::size_t I, class F>
decltype(auto) visit_from(std::size_t index, F&& f) {
  if constexpr (I + 1 == List::size) {
    return f(std::type_identity<typename List::template at<I>>{});
  } else {
    if (index == I) return f(std::type_identity<typename List::template at<I>>{});
    return visit_from<List, I + 1>(index, std::forward<F>(f));
  }
}
}  // namespace detail

/// The entry of `List` named `Name`; a name that is not in the list does not compile.
template <class List, FixedString Name>
  requires(List::index_of(Name.view()) < List::size)
using entry_named = typename List::template at<List::index_of(Name.view())>;

/// Calls `f(std::type_identity<Entry>{})` with the entry at `index` of `List`; all calls must
/// return the same type. An index past the end throws std::out_of_range.
template <class List, class F>
decltype(auto) visit_entry(std::size_t index, F&& f) {
  static_assert(detail::names_unique<List>(), "two entries of one list have the same name");
  if (index >= List::size)
    throw std::out_of_range("visit_entry: index " + std::to_string(index) + " of a list of " +
                            std::to_string(List::size) + " entries");
  return detail::visit_from<List, 0>(index, std::forward<F>(f));
}

}  // namespace grl::train
