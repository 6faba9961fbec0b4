#include "DragLaw.hpp"

#include "NamedAlternatives.hpp"

namespace sfe {

namespace {
	// A law that declares no `parameters` has none.
	template <class Law, class = void> struct DeclaresParameters : std::false_type { };
	template <class Law> struct DeclaresParameters<Law, std::void_t<decltype(Law::parameters)>> : std::true_type { };

	// Calls visit(parameter) for each LawParameter of the law's type.
	template <class Law, class Visit> void forEachParameter(Visit&& visit)
	{
		if constexpr (DeclaresParameters<Law>::value)
			for (const auto& parameter : Law::parameters) visit(parameter);
	}

	template <class Law> std::vector<ParameterDeclaration> declarationsOf()
	{
		std::vector<ParameterDeclaration> out;
		forEachParameter<Law>([&](const LawParameter<Law>& p) { out.push_back(p.declaration); });
		return out;
	}

	template <std::size_t... I> std::vector<std::pair<std::string, std::string>> descriptionsOf(std::index_sequence<I...>)
	{
		return {{std::variant_alternative_t<I, DragLaw>::name, std::variant_alternative_t<I, DragLaw>::description}...};
	}

	template <std::size_t... I> LawParameterTable tableOf(std::index_sequence<I...>)
	{
		return {{std::variant_alternative_t<I, DragLaw>::name, declarationsOf<std::variant_alternative_t<I, DragLaw>>()}...};
	}

	// The declaration of `name` in the law's type; throws naming the law and what it declares.
	template <class Law> const LawParameter<Law>& declared(const std::string& name)
	{
		const LawParameter<Law>* found = nullptr;
		std::string declaredNames;
		forEachParameter<Law>([&](const LawParameter<Law>& p) {
			if (name == p.declaration.name) found = &p;
			declaredNames += (declaredNames.empty() ? "" : ", ") + std::string(p.declaration.name);
		});
		if (!found)
			throw std::invalid_argument(name + ": dragLaw='" + Law::name + "' does not read it (its parameters: "
			                            + (declaredNames.empty() ? "none" : declaredNames) + ")");
		return *found;
	}
}

std::vector<std::string> dragLawNames() { return alternativeNames<DragLaw>(); }

std::vector<std::pair<std::string, std::string>> dragLawDescriptions()
{
	return descriptionsOf(std::make_index_sequence<std::variant_size_v<DragLaw>> {});
}

DragLaw makeDragLaw(const std::string& name) { return alternativeNamed<DragLaw>(name, "dragLaw"); }

std::string dragLawName(const DragLaw& law) { return alternativeName(law); }

LawParameterTable lawParameters() { return tableOf(std::make_index_sequence<std::variant_size_v<DragLaw>> {}); }

void setLawParameter(DragLaw& law, const std::string& name, const ParameterValue& value)
{
	std::visit(
	        [&](auto& l) {
		        using Law = std::decay_t<decltype(l)>;
		        const LawParameter<Law>& p = declared<Law>(name);
		        p.declaration.range.check(p.declaration.name, value);
		        p.set(l, value);
	        },
	        law);
}

ParameterValue lawParameter(const DragLaw& law, const std::string& name)
{
	return std::visit([&](const auto& l) { return declared<std::decay_t<decltype(l)>>(name).get(l); }, law);
}

void checkLawParameters(const DragLaw& law)
{
	std::visit(
	        [](const auto& l) {
		        using Law = std::decay_t<decltype(l)>;
		        forEachParameter<Law>([&](const LawParameter<Law>& p) { p.declaration.range.check(p.declaration.name, p.get(l)); });
	        },
	        law);
}

} // namespace sfe
