#include "convert.h"

#include <cmath>
#include <cstring>
#include <limits>

#include "framework/error.h"

namespace autorig::python {
namespace {

constexpr int max_depth = 256;

template <class Json>
py::object json_to_python(const Json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.template get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.template get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.template get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.template get<double>());
    case nlohmann::json::value_t::string:
      return py::str(j.template get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list list(j.size());
      std::size_t i = 0;
      for (const auto& item : j) list[i++] = json_to_python(item);
      return list;
    }
    case nlohmann::json::value_t::object: {
      py::dict dict;
      for (auto it = j.begin(); it != j.end(); ++it)
        dict[py::str(it.key())] = json_to_python(it.value());
      return dict;
    }
    case nlohmann::json::value_t::binary:
    case nlohmann::json::value_t::discarded:
      break;
  }
  return py::none();
}

// The name of a Python value's type, for messages.
std::string type_name(py::handle value) {
  return py::str(py::type::handle_of(value).attr("__name__"));
}

nlohmann::json python_to_json(py::handle value, const std::string& file, const std::string& pointer,
                              int depth) {
  if (depth > max_depth) throw Error(file, pointer, "the value is nested too deep");
  if (value.is_none()) return nullptr;
  if (PyBool_Check(value.ptr())) return value.ptr() == Py_True;
  if (PyLong_Check(value.ptr())) {
    int overflow = 0;
    long long v = PyLong_AsLongLongAndOverflow(value.ptr(), &overflow);
    if (overflow != 0) throw Error(file, pointer, "the whole number is too large");
    return v;
  }
  if (PyFloat_Check(value.ptr())) {
    double v = PyFloat_AsDouble(value.ptr());
    if (!std::isfinite(v)) throw Error(file, pointer, "expected a finite number");
    return v;
  }
  if (PyUnicode_Check(value.ptr())) return value.cast<std::string>();
  if (PyDict_Check(value.ptr())) {
    nlohmann::json out = nlohmann::json::object();
    for (auto [k, v] : py::reinterpret_borrow<py::dict>(value)) {
      if (!PyUnicode_Check(k.ptr()))
        throw Error(file, pointer, "expected text keys, got a key of type " + type_name(k));
      std::string key = k.cast<std::string>();
      out[key] = python_to_json(v, file, pointer + "/" + key, depth + 1);
    }
    return out;
  }
  if (PyList_Check(value.ptr()) || PyTuple_Check(value.ptr()) ||
      (PySequence_Check(value.ptr()) && !PyBytes_Check(value.ptr()) &&
       !PyByteArray_Check(value.ptr()))) {
    nlohmann::json out = nlohmann::json::array();
    py::sequence seq = py::reinterpret_borrow<py::sequence>(value);
    const std::size_t n = seq.size();
    for (std::size_t i = 0; i < n; ++i)
      out.push_back(python_to_json(seq[i], file, pointer + "/" + std::to_string(i), depth + 1));
    return out;
  }
  // numpy scalars and the like.
  if (PyIndex_Check(value.ptr()))
    return python_to_json(py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr())), file,
                          pointer, depth + 1);
  if (py::hasattr(value, "__float__")) {
    double v = PyFloat_AsDouble(value.ptr());
    if (v == -1.0 && PyErr_Occurred()) {
      PyErr_Clear();
      throw Error(file, pointer, "expected a number");
    }
    if (!std::isfinite(v)) throw Error(file, pointer, "expected a finite number");
    return v;
  }
  throw Error(
      file, pointer,
      "expected a JSON value (dict, list, str, number, bool or None), got " + type_name(value));
}

// The element kind of a buffer: what its struct-module format letter says, with its byte size.
struct ElementKind {
  enum Kind { signed_int, unsigned_int, floating, boolean } kind;
  std::size_t size;
};

ElementKind element_kind(const py::buffer_info& info, const std::string& file,
                         const std::string& what) {
  std::string format = info.format;
  if (!format.empty() && (format[0] == '>' || format[0] == '!'))
    throw Error(file, what,
                "big-endian buffers are not supported; convert the array to native byte order");
  if (!format.empty() && (format[0] == '@' || format[0] == '=' || format[0] == '<'))
    format.erase(0, 1);
  const std::size_t size = static_cast<std::size_t>(info.itemsize);
  if (format.size() == 1) {
    const char c = format[0];
    if (std::strchr("bhilqn", c) && (size == 1 || size == 2 || size == 4 || size == 8))
      return {ElementKind::signed_int, size};
    if (std::strchr("BHILQN", c) && (size == 1 || size == 2 || size == 4 || size == 8))
      return {ElementKind::unsigned_int, size};
    if (std::strchr("fd", c) && (size == 4 || size == 8)) return {ElementKind::floating, size};
    if (c == '?' && size == 1) return {ElementKind::boolean, size};
  }
  throw Error(file, what,
              "unsupported buffer element format '" + info.format +
                  "' (expected integers, float32 or float64)");
}

template <class T>
T load(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

double element_double(const char* p, const ElementKind& k) {
  switch (k.kind) {
    case ElementKind::floating:
      return k.size == 4 ? static_cast<double>(load<float>(p)) : load<double>(p);
    case ElementKind::signed_int:
      switch (k.size) {
        case 1:
          return load<std::int8_t>(p);
        case 2:
          return load<std::int16_t>(p);
        case 4:
          return load<std::int32_t>(p);
        default:
          return static_cast<double>(load<std::int64_t>(p));
      }
    case ElementKind::unsigned_int:
      switch (k.size) {
        case 1:
          return load<std::uint8_t>(p);
        case 2:
          return load<std::uint16_t>(p);
        case 4:
          return load<std::uint32_t>(p);
        default:
          return static_cast<double>(load<std::uint64_t>(p));
      }
    case ElementKind::boolean:
      return load<std::uint8_t>(p) ? 1.0 : 0.0;
  }
  return 0.0;
}

// A whole number from a buffer element; false for a negative one. Floating-point elements are
// refused by the caller.
bool element_index(const char* p, const ElementKind& k, std::uint64_t& out) {
  if (k.kind == ElementKind::signed_int) {
    std::int64_t v = 0;
    switch (k.size) {
      case 1:
        v = load<std::int8_t>(p);
        break;
      case 2:
        v = load<std::int16_t>(p);
        break;
      case 4:
        v = load<std::int32_t>(p);
        break;
      default:
        v = load<std::int64_t>(p);
        break;
    }
    if (v < 0) return false;
    out = static_cast<std::uint64_t>(v);
    return true;
  }
  switch (k.size) {
    case 1:
      out = load<std::uint8_t>(p);
      break;
    case 2:
      out = load<std::uint16_t>(p);
      break;
    case 4:
      out = load<std::uint32_t>(p);
      break;
    default:
      out = load<std::uint64_t>(p);
      break;
  }
  return true;
}

bool is_buffer(py::handle value) {
  return PyObject_CheckBuffer(value.ptr()) && !is_text(value);
}

double number(py::handle value, const std::string& file, const std::string& where) {
  if (is_text(value) || value.is_none() || PySequence_Check(value.ptr()))
    throw Error(file, where, "expected a number, got " + type_name(value));
  double v = PyFloat_AsDouble(value.ptr());
  if (v == -1.0 && PyErr_Occurred()) {
    PyErr_Clear();
    throw Error(file, where, "expected a number, got " + type_name(value));
  }
  return v;
}

std::uint64_t whole_number(py::handle value, std::uint64_t limit, const std::string& file,
                           const std::string& where) {
  if (PyFloat_Check(value.ptr()) || !PyIndex_Check(value.ptr()))
    throw Error(file, where, "expected a whole number, got " + type_name(value));
  py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr()));
  if (!index) {
    PyErr_Clear();
    throw Error(file, where, "expected a whole number, got " + type_name(value));
  }
  int overflow = 0;
  long long v = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
  if (overflow > 0 || (overflow == 0 && v > 0 && static_cast<std::uint64_t>(v) > limit))
    throw Error(file, where, "the number " + std::string(py::str(index)) + " is too large");
  if (overflow < 0 || v < 0)
    throw Error(file, where, "expected a whole number >= 0, got " + std::string(py::str(index)));
  return static_cast<std::uint64_t>(v);
}

std::string item(const std::string& what, std::size_t i) {
  return what + "[" + std::to_string(i) + "]";
}

// Reads every element of a buffer in C order, calling f(pointer, flat index).
template <class F>
void for_each_element(const py::buffer_info& info, F&& f) {
  const std::size_t ndim = static_cast<std::size_t>(info.ndim);
  if (ndim == 0) {
    f(static_cast<const char*>(info.ptr), 0);
    return;
  }
  std::vector<py::ssize_t> index(ndim, 0);
  for (std::size_t d = 0; d < ndim; ++d)
    if (info.shape[d] == 0) return;
  std::size_t flat = 0;
  while (true) {
    const char* p = static_cast<const char*>(info.ptr);
    for (std::size_t d = 0; d < ndim; ++d) p += index[d] * info.strides[d];
    f(p, flat++);
    std::size_t d = ndim;
    while (d > 0) {
      --d;
      if (++index[d] < info.shape[d]) break;
      index[d] = 0;
      if (d == 0) return;
    }
  }
}

}  // namespace

bool is_text(py::handle value) {
  return PyUnicode_Check(value.ptr()) || PyBytes_Check(value.ptr()) ||
         PyByteArray_Check(value.ptr());
}

py::object to_python(const nlohmann::ordered_json& json) {
  return json_to_python(json);
}
py::object to_python(const nlohmann::json& json) {
  return json_to_python(json);
}

nlohmann::json to_json(py::handle value, const std::string& file) {
  return python_to_json(value, file, "", 0);
}

std::vector<double> read_table(py::handle value, std::size_t columns, const std::string& file,
                               const std::string& what) {
  std::vector<double> out;
  if (is_buffer(value)) {
    py::buffer_info info = py::reinterpret_borrow<py::buffer>(value).request();
    const ElementKind kind = element_kind(info, file, what);
    const bool table = info.ndim == 2 && static_cast<std::size_t>(info.shape[1]) == columns;
    const bool flat = info.ndim == 1 && static_cast<std::size_t>(info.shape[0]) % columns == 0;
    if (!table && !flat) {
      std::string shape;
      for (py::ssize_t d = 0; d < info.ndim; ++d)
        shape += (d ? ", " : "") + std::to_string(info.shape[d]);
      throw Error(file, what,
                  "expected an array of shape (n, " + std::to_string(columns) +
                      ") or a flat array of n*" + std::to_string(columns) +
                      " numbers, got shape (" + shape + ")");
    }
    out.reserve(static_cast<std::size_t>(info.size));
    for_each_element(info,
                     [&](const char* p, std::size_t) { out.push_back(element_double(p, kind)); });
    return out;
  }
  if (is_text(value) || !PySequence_Check(value.ptr()))
    throw Error(file, what,
                "expected a sequence of rows of " + std::to_string(columns) +
                    " numbers or an array, got " + type_name(value));
  py::sequence rows = py::reinterpret_borrow<py::sequence>(value);
  const std::size_t n = rows.size();
  if (n == 0) return out;
  py::object first = rows[0];
  const bool flat = !is_text(first) && !PySequence_Check(first.ptr()) && !is_buffer(first);
  if (flat) {
    if (n % columns != 0)
      throw Error(file, what,
                  "a flat list needs a multiple of " + std::to_string(columns) + " numbers, got " +
                      std::to_string(n));
    out.reserve(n);
    for (std::size_t i = 0; i < n; ++i) out.push_back(number(rows[i], file, item(what, i)));
    return out;
  }
  out.reserve(n * columns);
  for (std::size_t i = 0; i < n; ++i) {
    py::object row = rows[i];
    if (is_buffer(row)) {
      std::vector<double> r = read_table(row, columns, file, item(what, i));
      if (r.size() != columns)
        throw Error(file, item(what, i), "expected " + std::to_string(columns) + " numbers");
      out.insert(out.end(), r.begin(), r.end());
      continue;
    }
    if (is_text(row) || !PySequence_Check(row.ptr()))
      throw Error(file, item(what, i),
                  "expected " + std::to_string(columns) + " numbers, got " + type_name(row));
    py::sequence r = py::reinterpret_borrow<py::sequence>(row);
    if (r.size() != columns)
      throw Error(
          file, item(what, i),
          "expected " + std::to_string(columns) + " numbers, got " + std::to_string(r.size()));
    for (std::size_t c = 0; c < columns; ++c)
      out.push_back(number(r[c], file, item(item(what, i), c)));
  }
  return out;
}

std::vector<std::uint32_t> read_indices(py::handle value, std::uint64_t limit,
                                        const std::string& file, const std::string& what) {
  std::vector<std::uint32_t> out;
  if (limit > std::numeric_limits<std::uint32_t>::max())
    limit = std::numeric_limits<std::uint32_t>::max();
  if (is_buffer(value)) {
    py::buffer_info info = py::reinterpret_borrow<py::buffer>(value).request();
    const ElementKind kind = element_kind(info, file, what);
    if (kind.kind == ElementKind::floating || kind.kind == ElementKind::boolean)
      throw Error(file, what,
                  "expected whole numbers (an integer array), got format '" + info.format + "'");
    out.reserve(static_cast<std::size_t>(info.size));
    for_each_element(info, [&](const char* p, std::size_t i) {
      std::uint64_t v = 0;
      if (!element_index(p, kind, v))
        throw Error(file, item(what, i), "expected a whole number >= 0, got a negative one");
      if (v > limit)
        throw Error(file, item(what, i), "the number " + std::to_string(v) + " is too large");
      out.push_back(static_cast<std::uint32_t>(v));
    });
    return out;
  }
  if (is_text(value) || !PySequence_Check(value.ptr()))
    throw Error(
        file, what,
        "expected a sequence of whole numbers or an integer array, got " + type_name(value));
  py::sequence seq = py::reinterpret_borrow<py::sequence>(value);
  const std::size_t n = seq.size();
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    out.push_back(static_cast<std::uint32_t>(whole_number(seq[i], limit, file, item(what, i))));
  return out;
}

void read_faces(py::handle faces, py::handle face_sizes, const std::string& file,
                std::vector<std::uint32_t>& face_start, std::vector<std::uint32_t>& face_vertices) {
  const std::uint64_t index_limit = std::numeric_limits<std::uint32_t>::max();
  face_start.assign(1, 0);
  face_vertices.clear();
  auto from_flat = [&](std::vector<std::uint32_t> flat) {
    face_vertices = std::move(flat);
    if (!face_sizes.is_none()) {
      std::vector<std::uint32_t> sizes = read_indices(face_sizes, index_limit, file, "face_sizes");
      std::uint64_t total = 0;
      for (std::uint32_t s : sizes) {
        total += s;
        face_start.push_back(
            static_cast<std::uint32_t>(std::min<std::uint64_t>(total, index_limit)));
      }
      if (total != face_vertices.size())
        throw Error(file, "face_sizes",
                    "the face sizes add up to " + std::to_string(total) + " indices, but " +
                        std::to_string(face_vertices.size()) + " were given");
      return;
    }
    if (face_vertices.size() % 3 != 0)
      throw Error(
          file, "faces",
          "a flat list of indices without face_sizes is read as triangles, but its length " +
              std::to_string(face_vertices.size()) + " is not a multiple of 3");
    for (std::size_t i = 3; i <= face_vertices.size(); i += 3)
      face_start.push_back(static_cast<std::uint32_t>(i));
  };
  if (is_buffer(faces)) {
    py::buffer_info info = py::reinterpret_borrow<py::buffer>(faces).request();
    if (info.ndim == 2 && face_sizes.is_none()) {
      const std::size_t corners = static_cast<std::size_t>(info.shape[1]);
      face_vertices = read_indices(faces, index_limit, file, "faces");
      const std::size_t rows = static_cast<std::size_t>(info.shape[0]);
      for (std::size_t f = 1; f <= rows; ++f)
        face_start.push_back(static_cast<std::uint32_t>(f * corners));
      return;
    }
    if (info.ndim != 1)
      throw Error(
          file, "faces",
          "expected an integer array of shape (faces, corners), or a flat one (with face_sizes, or "
          "triangles without)");
    from_flat(read_indices(faces, index_limit, file, "faces"));
    return;
  }
  if (is_text(faces) || !PySequence_Check(faces.ptr()))
    throw Error(file, "faces",
                "expected a sequence of faces (each a sequence of vertex indices) or an "
                "integer array, got " +
                    type_name(faces));
  py::sequence seq = py::reinterpret_borrow<py::sequence>(faces);
  const std::size_t n = seq.size();
  if (n > 0) {
    py::object first = seq[0];
    if (!is_text(first) && !PySequence_Check(first.ptr()) && !is_buffer(first)) {
      from_flat(read_indices(faces, index_limit, file, "faces"));
      return;
    }
  }
  if (!face_sizes.is_none())
    throw Error(file, "face_sizes",
                "face_sizes goes with a flat list of indices, not a list of faces");
  for (std::size_t f = 0; f < n; ++f) {
    std::vector<std::uint32_t> face =
        read_indices(seq[f], index_limit, file, "face " + std::to_string(f));
    face_vertices.insert(face_vertices.end(), face.begin(), face.end());
    face_start.push_back(static_cast<std::uint32_t>(face_vertices.size()));
  }
}

}  // namespace autorig::python
