#include "SettingsBindings.hpp"
#include "Bindings.hpp"

#include "flow/FlowModel.hpp"

#include <stdexcept>

namespace sfe::py {

namespace bp = boost::python;

namespace {
	bp::object valueOf(const bp::dict& values, const char* key)
	{
		if (!values.has_key(key)) throw std::invalid_argument(std::string("settings: '") + key + "' is missing");
		return values[key];
	}
	template <class T> T read(const bp::dict& values, const char* key)
	{
		bp::extract<T> value(valueOf(values, key));
		if (!value.check()) throw std::invalid_argument(std::string(key) + ": not of the type the model takes");
		return value();
	}
	Eigen::Vector3d readVector(const bp::dict& values, const char* key)
	{
		const bp::object v = valueOf(values, key);
		if (bp::len(v) != 3) throw std::invalid_argument(std::string(key) + ": expected 3 numbers");
		return Eigen::Vector3d(bp::extract<double>(v[0]), bp::extract<double>(v[1]), bp::extract<double>(v[2]));
	}

	// None: unset; a string: a word; a number: one number; a sequence: its numbers.
	ParameterValue parameterValue(const bp::object& v)
	{
		ParameterValue out;
		if (v.is_none()) return out;
		const bp::extract<std::string> word(v);
		if (word.check()) {
			out.word = word();
			return out;
		}
		if (bp::extract<double>(v).check()) {
			out.numbers.push_back(bp::extract<double>(v));
			return out;
		}
		for (bp::ssize_t i = 0, n = bp::len(v); i < n; ++i) out.numbers.push_back(bp::extract<double>(v[i]));
		return out;
	}
	bp::object pythonValue(const ParameterValue& v)
	{
		if (!v.word.empty()) return bp::object(v.word);
		if (v.numbers.empty()) return bp::object();
		if (v.numbers.size() == 1) return bp::object(v.numbers[0]);
		bp::list l;
		for (double x : v.numbers) l.append(x);
		return bp::tuple(l);
	}
	bp::dict rangeDict(const ParameterRange& r)
	{
		bp::dict d;
		d["count"] = r.count;
		d["lower"] = r.lower;
		d["lowerInclusive"] = r.lowerInclusive;
		d["nonZero"] = r.nonZero;
		bp::list words;
		for (const auto& w : r.words) words.append(w);
		d["words"] = words;
		d["optional"] = r.optional;
		d["numbersName"] = std::string(r.numbersName);
		return d;
	}
	// {law: [(name, default, range, help), ...]} in registry order of the laws, each law's in its order.
	bp::dict lawParameterTable()
	{
		bp::dict d;
		for (const auto& [law, parameters] : lawParameters()) {
			bp::list l;
			for (const ParameterDeclaration& p : parameters) l.append(bp::make_tuple(std::string(p.name), pythonValue(p.defaultValue), rangeDict(p.range), std::string(p.help)));
			d[law] = l;
		}
		return d;
	}

	// The settings of what a particle sees of the fields: the law, its reading of the void fraction,
	// and what sizes the cells.
	void readFields(const bp::dict& values, ModelSettings& s)
	{
		s.grid.cellSizeRelative = read<double>(values, "cellSizeRelative");
		const bp::object diameter = valueOf(values, "referenceDiameter"); // None: the group's
		s.referenceDiameter = diameter.is_none() ? 0.0 : bp::extract<double>(diameter)();
		s.law = makeDragLaw(read<std::string>(values, "dragLaw"));
		s.drag.voidfractionCorrection = read<bool>(values, "voidfractionCorrection");
		s.drag.interpolation = fieldInterpolations.parse(read<std::string>(values, "fieldInterpolation"));
		const bp::extract<std::string> refinementWord(valueOf(values, "voidFractionRefinement"));
		s.voidFractionRefinement = refinementWord.check() && refinementWord() == "auto" ? ModelSettings::automaticRefinement
		                                                                                : read<int>(values, "voidFractionRefinement");
	}

	// {fieldInterpolation, voidFractionRefinement}: what a particle sees with these values, the
	// automatic choices made (ModelSettings::resolved).
	bp::dict fieldsInUse(const bp::dict& values)
	{
		ModelSettings s;
		readFields(values, s);
		const ModelSettings r = s.resolved();
		bp::dict d;
		d["fieldInterpolation"] = std::string(fieldInterpolations.nameOf(r.drag.interpolation));
		d["voidFractionRefinement"] = r.refinementInUse();
		return d;
	}
}

ModelSettings settingsFrom(const bp::dict& values)
{
	ModelSettings s;
	readFields(values, s);
	for (const auto& [law, parameters] : lawParameters())
		if (law == dragLawName(s.law))
			for (const ParameterDeclaration& p : parameters) setLawParameter(s.law, p.name, parameterValue(valueOf(values, p.name)));
	s.drag.fluid = {read<double>(values, "fluidDensity"), read<double>(values, "fluidViscosity")};
	s.drag.attenuate = read<double>(values, "attenuate");
	s.drag.implicit = dragIntegrations.parse(read<std::string>(values, "dragIntegration"));
	s.flow.resistanceRatio = read<double>(values, "resistanceRatio");
	s.flow.volumeFractionThreshold = read<double>(values, "volumeFractionThreshold");
	s.flow.volumeFractionMax = read<double>(values, "volumeFractionMax");
	s.flow.inflowVelocity = read<double>(values, "inflowVelocity");
	s.flowModel = read<std::string>(values, "flowModel");
	s.pressureSolver = pressureSolvers.parse(read<std::string>(values, "pressureSolver"));
	s.binning = binningMethods.parse(read<std::string>(values, "volumeFractionMethod"));
	s.smoothing = read<int>(values, "smoothing");
	s.grid.lower = readVector(values, "lower");
	s.grid.upper = readVector(values, "upper");
	s.grid.axis = read<int>(values, "axis");
	s.grid.maxCells = read<long>(values, "maxCells");
	s.meshSamples = read<int>(values, "meshSamples");
	s.meshRole = meshRoles.parse(read<std::string>(values, "meshRole"));
	s.volumeCorrection = read<bool>(values, "volumeCorrection");
	s.ghostBins = read<int>(values, "ghostBins");
	return s;
}

void registerSettings()
{
	bp::def("fieldsInUse", &fieldsInUse, (bp::arg("values")),
	        "{fieldInterpolation, voidFractionRefinement}: what a particle sees of the fields with the engine's values "
	        "(dragLaw, voidfractionCorrection and both settings), 'auto' resolved.");
	bp::def("lawParameters", &lawParameterTable,
	        "{dragLaw: [(name, default, range, help), ...]}: the parameters each drag law declares, with what each accepts (range: "
	        "count, lower, lowerInclusive, nonZero, words, optional, numbersName) and its help text.");
}

} // namespace sfe::py
