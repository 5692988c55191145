// diffkin: the ids of an enumeration, as files, calls and messages spell them. Each enumeration
// has one table, beside its declaration, from which its id and its parsing both come; every
// table is spec/names.json's (cpp/tests/test_names.cpp holds them to it).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>

#include "error.hpp"

namespace diffkin {

/// A value of an enumeration and its id.
template <class E>
struct Named {
  E value;
  const char* id;
};

namespace names_detail {

/// `text` in double quotes, written as io_detail::printable writes it (spec/CONVENTIONS.md §8.1).
inline std::string quoted(std::string_view text) { return "\"" + io_detail::printable(text) + "\""; }

}  // namespace names_detail

/// The table of an enumeration E: every value with its id, in the order of spec/names.json,
/// and the error code of any other name.
template <class E, std::size_t N>
struct Names {
  const char* code;
  std::array<Named<E>, N> entries;

  /// The id of `value`; "?" for a value outside the table.
  constexpr const char* id(E value) const {
    for (const Named<E>& entry : entries) {
      if (entry.value == value) return entry.id;
    }
    return "?";
  }

  /// The value whose id is `id`. Throws Error(code): "<where>: expected "a", "b" or "c", got "x"".
  E parse(std::string_view id, const std::string& where) const {
    for (const Named<E>& entry : entries) {
      if (id == entry.id) return entry.value;
    }
    std::string expected;  // only for the message: the calls that parse a name per evaluation stay free of it
    for (std::size_t i = 0; i < N; ++i) {
      expected += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + names_detail::quoted(entries[i].id);
    }
    throw Error(code, where + ": expected " + expected + ", got " + names_detail::quoted(id));
  }
};

}  // namespace diffkin
