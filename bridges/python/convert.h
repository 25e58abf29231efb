// Conversions between Python objects and what the libraries take: JSON documents both ways (dicts,
// lists, numbers, strings), and number tables (positions, faces, joint data) read from any Python
// buffer (a numpy array, array.array, memoryview ...) or from nested sequences. Every problem with
// an input is an autorig::Error naming the argument ("<mesh>: at face 3: ..."), so a bridge's
// caller gets the same kind of sentence the CLI prints for a broken file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>
#include <nlohmann/json.hpp>

namespace autorig::python {

namespace py = pybind11;

// A JSON document as Python objects: objects become dicts (keys in the document's order), arrays
// lists, numbers int or float, null None.
py::object to_python(const nlohmann::ordered_json& json);
py::object to_python(const nlohmann::json& json);

// A Python value as JSON: dict (string keys), list or tuple, str, bool, int, float, None, and
// anything with __index__ or __float__ (numpy scalars). Throws Error(file, pointer) for anything
// else, or for a value nested too deep.
nlohmann::json to_json(py::handle value, const std::string& file);

// A table of `columns` numbers per row, row after row: from a buffer of shape (rows, columns) or a
// flat buffer whose length is a multiple of `columns`, or from a sequence of rows (each a sequence
// of `columns` numbers) or a flat sequence of numbers. Numbers must be finite.
std::vector<double> read_table(py::handle value, std::size_t columns, const std::string& file,
                               const std::string& what);

// Whole numbers from a buffer (any shape, read in C order) or a flat sequence; each must lie in
// [0, limit]. `what` names the argument in messages.
std::vector<std::uint32_t> read_indices(py::handle value, std::uint64_t limit,
                                        const std::string& file, const std::string& what);

// Faces as a start list and a flat index list (skinning::Mesh's layout), from: a buffer of shape
// (faces, corners) (every face the same size); a flat buffer or sequence of indices with
// `face_sizes` (how many indices each face takes; None for triangles); or a sequence of faces,
// each a sequence of indices of any length (n-gons). Indices are checked to be whole numbers >= 0;
// their range and the face sizes are checked with the mesh (check_mesh).
void read_faces(py::handle faces, py::handle face_sizes, const std::string& file,
                std::vector<std::uint32_t>& face_start, std::vector<std::uint32_t>& face_vertices);

// True for a non-empty str or bytes (which are sequences, but never tables of numbers).
bool is_text(py::handle value);

}  // namespace autorig::python
