#pragma once
/// \file The link between an application wire type and the vendors' generated code.
/// Specialisations of type_support<T>() are generated from idl/ (tools/idlgen).
#include <cstddef>
#include <span>
#include <string_view>

namespace bus {

namespace detail {
struct CycloneTypeOps;
struct FastddsTypeOps;
}  // namespace detail

/// Everything the bus needs to put one IDL type on the wire with either vendor.
struct TypeSupport {
  const char* type_name = "";  ///< the IDL scoped name, e.g. "msk::MeshPart"
  bool keyed = false;
  const char* idl_file = "";  ///< the idl/ file that defines the type
  std::string_view idl_text;  ///< that file's text (the schema a recorder stores)
  size_t max_key_length = 0;  ///< longest string key the wire allows (characters)
  /// Length of the longest string key of a sample of this type (0 when it has none).
  size_t (*longest_key)(const void* sample) = nullptr;
  const detail::CycloneTypeOps* cyclone = nullptr;  ///< null when Cyclone is not built
  const detail::FastddsTypeOps* fastdds = nullptr;  ///< null when Fast DDS is not built
};

/// The support of wire type T; specialised for every topic type of the contract.
template <class T>
const TypeSupport& type_support();

/// Every topic type of the wire contract.
std::span<const TypeSupport* const> all_type_supports();

/// The text of the idl/ file named `file` (e.g. "common.idl"), or empty when there is none.
std::string_view idl_file_text(std::string_view file) noexcept;

/// The support for an IDL type name, or nullptr when the contract has no such type.
const TypeSupport* find_type_support(std::string_view type_name) noexcept;

}  // namespace bus

// The specialisations for the contract's topic types, declared before any use instantiates
// type_support<T>() (the wire types themselves, wire/types.hpp, know nothing of the bus).
#include <wire/type_supports.hpp>
