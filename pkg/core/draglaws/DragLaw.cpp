#include "DragLaw.hpp"

#include <stdexcept>

namespace sfe {

namespace {
	template <std::size_t I = 0> DragLaw lawByName(const std::string& name)
	{
		if constexpr (I == std::variant_size_v<DragLaw>) {
			std::string valid;
			for (const auto& n : dragLawNames()) valid += (valid.empty() ? "" : ", ") + n;
			throw std::invalid_argument("dragLaw: unknown '" + name + "'; valid: " + valid);
		} else {
			using Law = std::variant_alternative_t<I, DragLaw>;
			if (name == Law::name) return Law {};
			return lawByName<I + 1>(name);
		}
	}
	template <std::size_t... I> std::vector<std::string> namesOf(std::index_sequence<I...>)
	{
		return {std::variant_alternative_t<I, DragLaw>::name...};
	}
}

std::vector<std::string> dragLawNames() { return namesOf(std::make_index_sequence<std::variant_size_v<DragLaw>> {}); }

DragLaw makeDragLaw(const std::string& name) { return lawByName(name); }

std::string dragLawName(const DragLaw& law)
{
	return std::visit([](const auto& l) { return std::string(std::decay_t<decltype(l)>::name); }, law);
}

} // namespace sfe
