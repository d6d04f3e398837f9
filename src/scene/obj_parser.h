// The fast reader of OBJ geometry (v, vn, vt, f and the statements around them), for the files
// of millions of triangles that scanners and exporters write: the file is read in blocks, each
// split at line ends into pieces parsed on oneTBB's threads and stitched in file order.
//
// It reads exactly what senca's full OBJ path (tinyobjloader 2.0.0rc10 after senca's own checks,
// obj_loader.cpp) reads, to the bit, for the statements it knows, and it knows the ones such files
// are made of: v (x y z, or x y z r g b), vn, vt (1 to 3 values), f (3 or 4 corners of the forms
// v, v/vt, v//vn, v/vt/vn, indices absolute or negative), usemtl, mtllib, o, g, s, comment lines
// and blank lines, with LF or CRLF line ends. Anything else (another statement, a polygon of
// more corners, a trailing comment, a value the full path refuses or reads in its own way, an
// index out of range, a mesh over the memory budget) makes it give up, and load_obj then takes
// the full path, which says what is wrong with the file and where, or reads what it allows.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace senca {

// The reader's arrays: resize leaves new elements unwritten (default-initialised), so that the
// threads that fill them are the ones that touch their pages.
template <class T>
struct DefaultInitAllocator : std::allocator<T> {
    template <class U>
    struct rebind {
        using other = DefaultInitAllocator<U>;
    };
    template <class U>
    void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
};
template <class T>
using ObjArray = std::vector<T, DefaultInitAllocator<T>>;

// A face corner: 0-based indices into ObjGeometry's arrays, -1 where the corner names none.
struct ObjCorner {
    int32_t v, vt, vn;
};

// A usemtl or mtllib statement, in file order, with the number of faces before it.
struct ObjMaterialStatement {
    size_t faces_before = 0;
    bool is_library = false;  // mtllib: text is the rest of the line; usemtl: the material name
    std::string text;
};

struct ObjGeometry {
    ObjArray<float> positions;  // 3 per v
    ObjArray<float> colors;     // 3 per v when every v has r g b, else empty
    ObjArray<float> normals;    // 3 per vn
    ObjArray<float> texcoords;  // 2 per vt (v = 0 where the line has only u)
    ObjArray<ObjCorner> corners;
    ObjArray<uint8_t> face_sizes;  // 3 or 4 corners per face, corners in order
    std::vector<ObjMaterialStatement> material_statements;
    bool every_corner_has_vn = false, some_corner_has_vt = false;  // (vn, vt: an index, not -1)

    size_t vertex_count() const { return positions.size() / 3; }
    size_t triangle_count() const;
};

// The geometry of the OBJ file at path, or nothing where the file holds anything the fast reader
// leaves to the full path (or cannot be opened).
std::optional<ObjGeometry> read_obj_geometry(const std::string& path);

// The same for OBJ text in memory (what the tests use to place pieces' borders anywhere):
// piece_bytes is the size the text is cut into before each cut moves to the next line end.
std::optional<ObjGeometry> read_obj_geometry_text(const char* text, size_t size, size_t piece_bytes);

// How tinyobjloader splits the quad (p0, p1, p2, p3) (positions, 3 floats each): along its
// shorter diagonal, into (0, 1, 2) (0, 2, 3) when |p2 - p0| < |p3 - p1|, else (0, 1, 3) (1, 2, 3),
// in its float arithmetic. True for the first split.
bool quad_splits_along_02(const float* p0, const float* p1, const float* p2, const float* p3);

}  // namespace senca
