// A parameter of a drag law, as the law declares it beside its fields: the keyword, its default,
// what it accepts, its help text, and how a given value reaches the law and is read back. The registry exports
// the declarations (DragLaw.hpp: lawParameters), so that the bindings set them by keyword and
// Python builds its defaults and checks from the same declaration.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace sfe {

// A value as given: a word, or numbers; neither: unset (Python's None).
struct ParameterValue {
	std::string word;
	std::vector<double> numbers;
	bool unset() const { return word.empty() && numbers.empty(); }
};

// What a parameter accepts: `count` finite numbers, each above `lower` (or at it when
// lowerInclusive), not all zero when nonZero; or one of `words`; or unset when optional.
// numbersName says in words what the numbers are ("a0..a8", "(x, y, z)").
struct ParameterRange {
	std::size_t count {1};
	double lower {-std::numeric_limits<double>::infinity()};
	bool lowerInclusive {true};
	bool nonZero {false};
	std::vector<std::string> words;
	bool optional {false};
	const char* numbersName {""};

	// Throws std::invalid_argument "<name>: ..." naming what it accepts.
	void check(const char* name, const ParameterValue& v) const
	{
		const std::string key(name);
		if (v.unset()) {
			if (!optional) throw std::invalid_argument(key + ": required" + acceptedText());
			return;
		}
		if (!v.word.empty()) {
			for (const auto& w : words)
				if (w == v.word) return;
			throw std::invalid_argument(key + ": unknown '" + v.word + "'" + acceptedText());
		}
		if (v.numbers.size() != count) throw std::invalid_argument(key + ": expected " + std::to_string(count) + " numbers" + acceptedText());
		bool anyNonZero = false;
		for (double x : v.numbers) {
			if (!std::isfinite(x) || x < lower || (x == lower && !lowerInclusive)) throw std::invalid_argument(key + ": out of range" + acceptedText());
			anyNonZero = anyNonZero || x != 0;
		}
		if (nonZero && !anyNonZero) throw std::invalid_argument(key + ": must not be all zero" + acceptedText());
	}

	std::string acceptedText() const
	{
		std::string text = "; accepted: ";
		for (const auto& w : words) text += "'" + w + "', ";
		text += count == 1 ? "a number" : std::to_string(count) + " numbers " + numbersName;
		if (std::isfinite(lower)) text += std::string(count == 1 ? "" : " each") + (lowerInclusive ? " >= " : " > ") + shortNumber(lower);
		if (nonZero) text += ", not all zero";
		if (optional) text += ", or None";
		return text;
	}

private:
	static std::string shortNumber(double x)
	{
		std::string s = std::to_string(x);
		s.erase(s.find_last_not_of('0') + 1);
		if (!s.empty() && s.back() == '.') s.pop_back();
		return s;
	}
};

// count numbers, each above zero (no word, required).
inline ParameterRange positiveNumbers(std::size_t count)
{
	ParameterRange range;
	range.count = count, range.lower = 0.0, range.lowerInclusive = false;
	return range;
}

// What the registry exports of a parameter: no law type in it. help is the attribute's text in
// help() and doc/attributes.md.
struct ParameterDeclaration {
	const char* name;
	ParameterValue defaultValue;
	ParameterRange range;
	const char* help;
};

// A law's parameter: its declaration, and where a checked value goes in the law (set) and how the
// law's value is read back (get: unset where the law holds none).
template <class Law> struct LawParameter {
	ParameterDeclaration declaration;
	void (*set)(Law&, const ParameterValue&);
	ParameterValue (*get)(const Law&);
};

template <class Law, std::size_t N> using LawParameters = std::array<LawParameter<Law>, N>;

} // namespace sfe
