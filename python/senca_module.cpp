// senca's Python module, senca._senca (python/senca/__init__.py is the package around it): the
// C++ API (include/senca/senca.h) on numpy arrays. Scenes are scene-file documents built from
// Python values (dicts, lists, numbers, strings, numpy arrays); images are float32 arrays of
// shape (height, width, 3), linear radiance; the GIL is released while a frame renders.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <filesystem>
#include <string>

#include "senca/senca.h"

namespace py = pybind11;
namespace api = senca::api;

namespace {

// A Python value as a scene file's value: bool, int, float, str, a list, tuple or numpy array
// (an array), a dict (a table); numpy scalars as their Python value.
api::Value to_value(const py::handle& object, const std::string& where) {
    if (py::isinstance<py::bool_>(object)) return api::Value(object.cast<bool>());
    if (py::isinstance<py::int_>(object)) return api::Value(object.cast<int64_t>());
    if (py::isinstance<py::float_>(object)) return api::Value(object.cast<double>());
    if (py::isinstance<py::str>(object)) return api::Value(object.cast<std::string>());
    if (py::isinstance<py::array>(object)) return to_value(object.attr("tolist")(), where);
    if (py::hasattr(object, "dtype") && py::hasattr(object, "item")) return to_value(object.attr("item")(), where);  // numpy scalar
    if (py::isinstance<py::dict>(object)) {
        api::Table table;
        for (const auto& [key, item] : object.cast<py::dict>()) {
            const std::string name = py::str(key);
            table.emplace_back(name, to_value(item, where + "." + name));
        }
        return api::Value(std::move(table));
    }
    if (py::isinstance<py::list>(object) || py::isinstance<py::tuple>(object)) {
        std::vector<api::Value> items;
        size_t i = 0;
        for (const py::handle& item : object) items.push_back(to_value(item, where + "[" + std::to_string(i++) + "]"));
        return api::Value(std::move(items));
    }
    throw py::type_error(where + ": a " + std::string(py::str(object.get_type().attr("__name__"))) +
                         " is not a scene file value (a number, bool, str, list, tuple, dict or numpy array)");
}

api::Table to_table(const py::dict& dict, const std::string& where) { return to_value(dict, where).table(); }

// An (H, W, 3) float32 array of an image (a copy: the array owns its memory).
py::array_t<float> to_array(const api::Image& image) {
    py::array_t<float> array({image.height, image.width, 3});
    std::copy(image.pixels.begin(), image.pixels.end(), array.mutable_data());
    return array;
}

api::Image from_array(const py::array& any, const char* what) {
    const auto array = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(any);
    if (!array || array.ndim() != 3 || array.shape(2) != 3)
        throw py::value_error(std::string(what) + ": expected an array of shape (height, width, 3)");
    api::Image image{int(array.shape(1)), int(array.shape(0)), {}};
    image.pixels.assign(array.data(), array.data() + array.size());
    return image;
}

template <typename T>
std::vector<T> flat(const py::object& object, const char* what, int columns) {
    if (object.is_none()) return {};
    const auto array = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(object);
    if (!array) throw py::value_error(std::string(what) + ": expected an array of numbers");
    if (!(array.ndim() == 2 && array.shape(1) == columns) && array.ndim() != 1)
        throw py::value_error(std::string(what) + ": expected an array of shape (n, " + std::to_string(columns) + ")");
    return std::vector<T>(array.data(), array.data() + array.size());
}

api::MeshData mesh_data(const py::object& positions, const py::object& indices, const py::object& normals,
                        const py::object& texcoords, const py::object& colors) {
    api::MeshData mesh;
    mesh.positions = flat<float>(positions, "positions", 3);
    mesh.indices = flat<uint32_t>(indices, "indices", 3);
    mesh.normals = flat<float>(normals, "normals", 3);
    mesh.texcoords = flat<float>(texcoords, "texcoords", 2);
    mesh.colors = flat<float>(colors, "colors", 3);
    return mesh;
}

api::RenderSettings settings_of(const std::string& backend, const std::optional<std::string>& shading,
                                const std::optional<std::string>& specular, const std::optional<std::pair<int, int>>& size,
                                std::optional<int> samples, int spp, int max_depth, uint32_t seed, const std::string& filter,
                                int threads, bool passes, int gpu) {
    api::RenderSettings settings;
    settings.backend = backend;
    settings.shading = shading;
    settings.specular = specular;
    if (size) {
        settings.width = size->first;
        settings.height = size->second;
    }
    settings.samples = samples;
    settings.spp = spp;
    settings.max_depth = max_depth;
    settings.seed = seed;
    settings.filter = filter;
    settings.threads = threads;
    settings.passes = passes;
    settings.gpu = gpu;
    return settings;
}

}  // namespace

PYBIND11_MODULE(_senca, m) {
    m.doc() = "senca's compiled core; use the package `senca`.";
    m.attr("__version__") = api::version();

    // Exceptions, each message the command's one line: Error, the base; InputError (bad input) a
    // ValueError too, and MissingFileError, the InputError of a file that is not there, a
    // FileNotFoundError too; RenderError (the render could not finish) a RuntimeError too.
    // InputErrors carry .file and .line (0: not known).
    const auto make_class = [&](const char* name, std::initializer_list<PyObject*> bases) {
        py::tuple base_tuple(bases.size());
        size_t i = 0;
        for (PyObject* base : bases) base_tuple[i++] = py::reinterpret_borrow<py::object>(base);
        py::object cls = py::reinterpret_steal<py::object>(
            PyErr_NewException((std::string("senca.") + name).c_str(), base_tuple.ptr(), nullptr));
        m.attr(name) = cls;
        return cls;
    };
    static py::object error = make_class("Error", {PyExc_Exception});
    static py::object input_error = make_class("InputError", {error.ptr(), PyExc_ValueError});
    static py::object missing_file_error = make_class("MissingFileError", {input_error.ptr(), PyExc_FileNotFoundError});
    static py::object render_error = make_class("RenderError", {error.ptr(), PyExc_RuntimeError});
    py::register_exception_translator([](std::exception_ptr thrown) {
        const auto raise = [](const py::object& cls, const py::object& exception) { PyErr_SetObject(cls.ptr(), exception.ptr()); };
        try {
            if (thrown) std::rethrow_exception(thrown);
        } catch (const senca::InputError& e) {
            std::error_code ec;
            const bool missing = !e.file().empty() && !std::filesystem::exists(e.file(), ec);
            const py::object& cls = missing ? missing_file_error : input_error;
            py::object exception = cls(e.what());
            exception.attr("file") = py::str(e.file());
            exception.attr("line") = py::int_(e.line());
            if (missing) exception.attr("filename") = py::str(e.file());
            raise(cls, exception);
        } catch (const senca::RenderError& e) {
            raise(render_error, render_error(e.what()));
        } catch (const senca::Error& e) {
            raise(error, error(e.what()));
        }
    });

    py::class_<api::Scene>(m, "_Scene")
        .def(py::init<>())
        .def_static("load", &api::Scene::load, py::arg("path"))
        .def_static("parse", &api::Scene::parse, py::arg("text"), py::arg("folder") = ".", py::arg("name") = "<scene>")
        .def(
            "set", [](api::Scene& scene, const std::string& path, const py::object& value) { scene.set(path, to_value(value, path)); },
            py::arg("path"), py::arg("value"))
        .def(
            "add", [](api::Scene& scene, const std::string& kind, const py::dict& table) { return scene.add(kind, to_table(table, kind)); },
            py::arg("kind"), py::arg("table"))
        .def(
            "add_mesh",
            [](api::Scene& scene, const std::string& name, const py::object& positions, const py::object& indices,
               const py::object& normals, const py::object& texcoords, const py::object& colors) {
                scene.add_mesh(name, mesh_data(positions, indices, normals, texcoords, colors));
            },
            py::arg("name"), py::arg("positions"), py::arg("indices"), py::arg("normals") = py::none(),
            py::arg("texcoords") = py::none(), py::arg("colors") = py::none())
        .def("toml", &api::Scene::toml)
        .def("summary", [](const api::Scene& scene) {
            const api::Scene::Summary s = scene.summary();
            py::dict d;
            d["size"] = py::make_tuple(s.width, s.height);
            d["lights"] = s.lights;
            d["materials"] = s.materials;
            d["triangles"] = s.triangles;
            d["vertices"] = s.vertices;
            d["warnings"] = s.warnings;
            return d;
        });

    m.def(
        "render",
        [](const api::Scene& scene, const std::string& backend, const std::optional<std::string>& shading,
           const std::optional<std::string>& specular, const std::optional<std::pair<int, int>>& size, std::optional<int> samples,
           int spp, int max_depth, uint32_t seed, const std::string& filter, int threads, bool passes, int gpu) {
            const api::RenderSettings settings =
                settings_of(backend, shading, specular, size, samples, spp, max_depth, seed, filter, threads, passes, gpu);
            api::RenderResult result;
            {
                py::gil_scoped_release release;
                result = api::render(scene, settings);
            }
            py::dict images;
            images["color"] = to_array(result.color);
            for (const auto& [name, image] : result.passes) images[py::str(name)] = to_array(image);
            images["milliseconds"] = result.milliseconds;
            return images;
        },
        py::arg("scene"), py::arg("backend"), py::arg("shading"), py::arg("specular"), py::arg("size"), py::arg("samples"),
        py::arg("spp"), py::arg("max_depth"), py::arg("seed"), py::arg("filter"), py::arg("threads"), py::arg("passes"),
        py::arg("gpu"));

    m.def(
        "compare",
        [](const api::Scene& scene, const std::vector<std::string>& backends, const std::optional<std::pair<int, int>>& size,
           std::optional<int> samples, int spp, int max_depth, uint32_t seed, int threads) {
            const api::RenderSettings settings =
                settings_of("raster", std::nullopt, std::nullopt, size, samples, spp, max_depth, seed, "box", threads, false, -1);
            api::Image sheet;
            {
                py::gil_scoped_release release;
                sheet = api::compare(scene, backends, settings);
            }
            return to_array(sheet);
        },
        py::arg("scene"), py::arg("backends"), py::arg("size"), py::arg("samples"), py::arg("spp"), py::arg("max_depth"),
        py::arg("seed"), py::arg("threads"));

    m.def(
        "encode",
        [](const py::array& image, const std::string& transfer, float exposure, const std::string& tone_map) {
            const api::Image8 encoded = api::encode(from_array(image, "encode"), {transfer, exposure, tone_map});
            py::array_t<uint8_t> array({encoded.height, encoded.width, 3});
            std::copy(encoded.pixels.begin(), encoded.pixels.end(), array.mutable_data());
            return array;
        },
        py::arg("image"), py::arg("transfer"), py::arg("exposure"), py::arg("tone_map"));

    m.def(
        "png_bytes",
        [](const py::array& encoded) {
            const auto array = py::array_t<uint8_t, py::array::c_style | py::array::forcecast>::ensure(encoded);
            if (!array || array.ndim() != 3 || array.shape(2) != 3)
                throw py::value_error("png_bytes: expected a uint8 array of shape (height, width, 3)");
            api::Image8 image{int(array.shape(1)), int(array.shape(0)), {array.data(), array.data() + array.size()}};
            const std::vector<uint8_t> bytes = api::png_bytes(image);
            return py::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size());
        },
        py::arg("encoded"));

    m.def(
        "output_encoding",
        [](const api::Scene& scene) {
            const api::Encoding e = api::output_encoding(scene);
            return py::make_tuple(e.transfer, e.exposure, e.tone_map);
        },
        py::arg("scene"));

    m.def(
        "write_image",
        [](const std::string& path, const py::array& image, const std::string& transfer, float exposure, const std::string& tone_map) {
            api::write_image(path, from_array(image, "write_image"), {transfer, exposure, tone_map});
        },
        py::arg("path"), py::arg("image"), py::arg("transfer"), py::arg("exposure"), py::arg("tone_map"));

    m.def(
        "draw_label",
        [](const py::array& image, int x, int y, const std::string& text, float pixel_height, std::array<float, 3> colour) {
            api::Image pixels = from_array(image, "label");
            api::draw_label(pixels, x, y, text, pixel_height, colour[0], colour[1], colour[2]);
            return to_array(pixels);
        },
        py::arg("image"), py::arg("x"), py::arg("y"), py::arg("text"), py::arg("pixel_height"), py::arg("colour"));

    m.def("read_image", [](const std::string& path) { return to_array(api::read_image(path)); }, py::arg("path"));
}
