// The words a setting takes, each naming one value of an enum, in the order errors and Python list
// them. Each enum's vocabulary stands beside the enum, so the bindings parse and name its values,
// and Python builds its checks from vocabularies() (pkg/python), from one list.
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace sfe {

template <class Value, std::size_t N> struct Vocabulary {
	const char* setting;
	std::array<std::pair<const char*, Value>, N> words;

	std::vector<std::string> names() const
	{
		std::vector<std::string> out;
		for (const auto& w : words) out.emplace_back(w.first);
		return out;
	}
	// The value a word names; else throws std::invalid_argument "<setting>: unknown '<word>'; valid: <words>".
	Value parse(const std::string& word) const
	{
		for (const auto& w : words)
			if (word == w.first) return w.second;
		std::string valid;
		for (const auto& w : words) valid += (valid.empty() ? "" : ", ") + std::string(w.first);
		throw std::invalid_argument(std::string(setting) + ": unknown '" + word + "'; valid: " + valid);
	}
	const char* nameOf(Value v) const
	{
		for (const auto& w : words)
			if (w.second == v) return w.first;
		throw std::logic_error(std::string(setting) + ": a value with no word");
	}
};

} // namespace sfe
