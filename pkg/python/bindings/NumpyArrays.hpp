// Copies between numpy arrays and the core's std::vector storage, with shape checks at the boundary.
#pragma once

#include <Eigen/Core>
#include <boost/python.hpp>
#include <boost/python/numpy.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace sfe::py {

namespace bp = boost::python;
namespace np = boost::python::numpy;

inline bp::tuple shapeTuple(const std::vector<Py_intptr_t>& shape)
{
	bp::list l;
	for (auto n : shape) l.append(n);
	return bp::tuple(l);
}

template <class T> np::ndarray toNumpy(const std::vector<T>& v, const std::vector<Py_intptr_t>& shape)
{
	np::ndarray a = np::empty(shapeTuple(shape), np::dtype::get_builtin<T>());
	std::copy(v.begin(), v.end(), reinterpret_cast<T*>(a.get_data()));
	return a;
}

inline np::ndarray toNumpy(const std::vector<Eigen::Vector3d>& v, std::vector<Py_intptr_t> shape)
{
	shape.push_back(3);
	np::ndarray a = np::empty(shapeTuple(shape), np::dtype::get_builtin<double>());
	auto* out = reinterpret_cast<double*>(a.get_data());
	for (std::size_t i = 0; i < v.size(); ++i)
		for (int k = 0; k < 3; ++k) out[3 * i + k] = v[i][k];
	return a;
}

// A contiguous array of T with `rows` rows of `cols` values (cols == 0: one-dimensional).
template <class T> const T* checkedData(const np::ndarray& a, std::size_t rows, int cols, const char* what)
{
	const bool shapeOk = cols == 0 ? (a.get_nd() == 1 && std::size_t(a.shape(0)) == rows)
	                                : (a.get_nd() == 2 && std::size_t(a.shape(0)) == rows && a.shape(1) == cols);
	if (!shapeOk) throw std::invalid_argument(std::string(what) + ": expected " + std::to_string(rows) + (cols ? " x " + std::to_string(cols) : "") + " values");
	if (a.get_dtype() != np::dtype::get_builtin<T>()) throw std::invalid_argument(std::string(what) + ": wrong dtype");
	if (!(a.get_flags() & np::ndarray::C_CONTIGUOUS)) throw std::invalid_argument(std::string(what) + ": array must be C-contiguous");
	return reinterpret_cast<const T*>(a.get_data());
}

} // namespace sfe::py
