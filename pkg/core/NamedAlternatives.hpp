// A registry built from a std::variant whose alternatives each declare a static `name`: the names in
// the variant's order, the default-constructed alternative of a name, and the name of a value. The
// drag laws and the flow models are registered this way, so that a new alternative of the variant
// is named, parsed and listed in errors with no other change.
#pragma once

#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace sfe {

namespace detail {
	template <class Variant, std::size_t... I> std::vector<std::string> namesOf(std::index_sequence<I...>)
	{
		return {std::variant_alternative_t<I, Variant>::name...};
	}
	template <class Variant, std::size_t I = 0> Variant alternativeNamed(const std::string& name, const char* setting)
	{
		if constexpr (I == std::variant_size_v<Variant>) {
			std::string valid;
			for (const auto& n : namesOf<Variant>(std::make_index_sequence<std::variant_size_v<Variant>> {})) valid += (valid.empty() ? "" : ", ") + n;
			throw std::invalid_argument(std::string(setting) + ": unknown '" + name + "'; valid: " + valid);
		} else {
			using Alternative = std::variant_alternative_t<I, Variant>;
			if (name == Alternative::name) return Alternative {};
			return alternativeNamed<Variant, I + 1>(name, setting);
		}
	}
}

// The names of the alternatives, in the variant's order.
template <class Variant> std::vector<std::string> alternativeNames()
{
	return detail::namesOf<Variant>(std::make_index_sequence<std::variant_size_v<Variant>> {});
}

// The default-constructed alternative called `name` (names are exact); else throws
// std::invalid_argument "<setting>: unknown '<name>'; valid: <every name, in order>".
template <class Variant> Variant alternativeNamed(const std::string& name, const char* setting)
{
	return detail::alternativeNamed<Variant>(name, setting);
}

template <class Variant> std::string alternativeName(const Variant& value)
{
	return std::visit([](const auto& v) { return std::string(std::decay_t<decltype(v)>::name); }, value);
}

} // namespace sfe
