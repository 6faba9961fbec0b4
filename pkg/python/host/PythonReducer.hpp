// The FieldReducer of a distributed run, on a Python object (simplifiedfluid.distributed.MpiReducer:
// mpi4py on YADE's mpy.comm). Runs with the GIL held.
#pragma once

#include "bindings/NumpyArrays.hpp"

#include "parallel/FieldReducer.hpp"

#include <optional>

namespace sfe::py {

// sum(a) and max(a) reduce the numpy array a in place, allgather(a) returns
// every rank's a, exchange(send, receive) swaps arrays point to point. Runs with the GIL held.
class PythonReducer : public FieldReducer {
public:
	explicit PythonReducer(bp::object reducer) : object(std::move(reducer)) { }
	void sum(double* values, std::size_t count) const override { object.attr("sum")(view(values, count)); }
	void max(double* values, std::size_t count) const override { object.attr("max")(view(values, count)); }
	int rank() const override { return bp::extract<int>(object.attr("rank")); }
	int size() const override { return bp::extract<int>(object.attr("size")); }
	std::vector<double> allgather(const double* values, std::size_t count) const override
	{
		const np::ndarray all = bp::extract<np::ndarray>(object.attr("allgather")(view(const_cast<double*>(values), count)));
		const std::size_t n = count * size();
		const double* a = checkedData<double>(all, n, 0, "allgather");
		return std::vector<double>(a, a + n);
	}
	void exchange(const std::vector<std::vector<double>>& send, std::vector<std::vector<double>>& receive) const override
	{
		bp::list out, in;
		for (std::size_t r = 0; r < send.size(); ++r) {
			out.append(view(const_cast<double*>(send[r].data()), send[r].size()));
			in.append(view(receive[r].data(), receive[r].size()));
		}
		object.attr("exchange")(out, in);
	}

private:
	bp::object object;
	static np::ndarray view(double* values, std::size_t count)
	{
		return np::from_data(values, np::dtype::get_builtin<double>(), bp::make_tuple(Py_intptr_t(count)), bp::make_tuple(sizeof(double)),
		                     bp::object());
	}
};
inline std::optional<PythonReducer> reducerOf(const bp::object& reducer)
{
	return reducer.is_none() ? std::nullopt : std::optional<PythonReducer>(PythonReducer(reducer));
}

} // namespace sfe::py
