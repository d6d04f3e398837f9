// The fast OBJ geometry reader (scene/obj_parser.h): its pieces stitched at any cut, its line ends
// and indices, what it leaves to the full path, and load_obj's models through it equal, to the
// bit, to those of the full path (load_obj_in_full).
#include "scene/obj_parser.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>

#include "core/error.h"
#include "scene/obj_loader.h"
#include "test_support.h"

using namespace senca;

namespace {

std::string write_obj(const std::string& text, const std::string& name) {
    static const std::string dir = test::scratch_dir();
    return test::write_file(dir, name, text);
}

std::optional<ObjGeometry> read_text(const std::string& text, size_t piece_bytes = size_t(1) << 20) {
    return read_obj_geometry_text(text.data(), text.size(), piece_bytes);
}

template <class A, class B>
bool same_bits(const A& a, const B& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0);
}

void expect_same_geometry(const ObjGeometry& a, const ObjGeometry& b) {
    EXPECT_TRUE(same_bits(a.positions, b.positions));
    EXPECT_TRUE(same_bits(a.colors, b.colors));
    EXPECT_TRUE(same_bits(a.normals, b.normals));
    EXPECT_TRUE(same_bits(a.texcoords, b.texcoords));
    EXPECT_TRUE(same_bits(a.corners, b.corners));
    EXPECT_TRUE(same_bits(a.face_sizes, b.face_sizes));
    ASSERT_EQ(a.material_statements.size(), b.material_statements.size());
    for (size_t i = 0; i < a.material_statements.size(); ++i) {
        EXPECT_EQ(a.material_statements[i].faces_before, b.material_statements[i].faces_before);
        EXPECT_EQ(a.material_statements[i].is_library, b.material_statements[i].is_library);
        EXPECT_EQ(a.material_statements[i].text, b.material_statements[i].text);
    }
}

void expect_same_model(const ObjModel& a, const ObjModel& b) {
    EXPECT_TRUE(same_bits(a.mesh.positions, b.mesh.positions));
    EXPECT_TRUE(same_bits(a.mesh.normals, b.mesh.normals));
    EXPECT_TRUE(same_bits(a.mesh.texcoords, b.mesh.texcoords));
    EXPECT_TRUE(same_bits(a.mesh.colors, b.mesh.colors));
    EXPECT_TRUE(same_bits(a.mesh.indices, b.mesh.indices));
    EXPECT_TRUE(same_bits(a.mesh.material_ids, b.mesh.material_ids));
    EXPECT_TRUE(same_bits(a.mesh.textured_triangles, b.mesh.textured_triangles));
    EXPECT_EQ(a.normals_from_file, b.normals_from_file);
    EXPECT_EQ(a.warnings, b.warnings);
    ASSERT_EQ(a.materials.size(), b.materials.size());
    for (size_t i = 0; i < a.materials.size(); ++i) {
        EXPECT_EQ(a.materials[i].name, b.materials[i].name);
        EXPECT_EQ(a.materials[i].diffuse.x, b.materials[i].diffuse.x);
        EXPECT_EQ(a.materials[i].shininess, b.materials[i].shininess);
    }
}

// Loads path both ways, checking that the fast reader took it and that the models agree.
ObjModel expect_fast_and_full_agree(const std::string& path) {
    EXPECT_TRUE(read_obj_geometry(path).has_value()) << path << " went to the full path";
    ObjModel fast = load_obj(path);
    expect_same_model(fast, load_obj_in_full(path));
    return fast;
}

// Quads and triangles of a 4 x 3 grid of positions, with texcoords and normals, relative and
// absolute indices, a group, a smoothing statement and comments.
const char* const kGrid =
    "# a grid\n"
    "o grid\n"
    "v 0 0 0\nv 1 0 0\nv 2 0 0.5\nv 3 0 0\n"
    "v 0 1 0\nv 1 1 0.25\nv 2 1 0\nv 3 1 0\n"
    "v 0 2 0\nv 1 2 0\nv 2 2 0\nv 3.5 2 0\n"
    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
    "vn 0 0 1\nvn 0 0.5 2\n"
    "g left\n"
    "s 1\n"
    "f 1/1/1 2/2/1 6/3/1 5/4/1\n"
    "f -11/1/-2 -10/2/-2 -6/3/-2\n"
    "\n"
    "g right\n"
    "s off\n"
    "f 3/1/2 4/2/2 8/3/2 7/4/2\n"
    "f 5/1/1 6/2/1 10/3/1 9/4/1\n"
    "f 7//2 8//1 12//2\n"
    "f -6/-1/-1 -5/-2/-2 -1/-3/-1 -2/-4/-2\n";

}  // namespace

TEST(ObjParser, ReadsTheStatements) {
    const auto g = read_text(kGrid);
    ASSERT_TRUE(g);
    EXPECT_EQ(g->vertex_count(), 12u);
    EXPECT_EQ(g->normals.size(), 6u);
    EXPECT_EQ(g->texcoords.size(), 8u);
    ASSERT_EQ(g->face_sizes.size(), 6u);
    EXPECT_EQ(g->corners.size(), 4u + 3 + 4 + 4 + 3 + 4);
    EXPECT_EQ(g->triangle_count(), 10u);
    EXPECT_FLOAT_EQ(g->positions[3 * 11], 3.5f);
    // f -11/1/-2 ...: 12 positions and 2 normals defined so far, so -11 is v 2 and -2 is vn 1.
    EXPECT_EQ(g->corners[4].v, 1);
    EXPECT_EQ(g->corners[4].vn, 0);
    // f 7//2: no texcoord.
    EXPECT_EQ(g->corners[15].vt, -1);
    EXPECT_EQ(g->corners[15].vn, 1);
    // The last face: -6/-1/-1 is v 7, vt 4, vn 2; -2/-4/-2 is v 11, vt 1, vn 1.
    EXPECT_EQ(g->corners[18].v, 6);
    EXPECT_EQ(g->corners[18].vt, 3);
    EXPECT_EQ(g->corners[18].vn, 1);
    EXPECT_EQ(g->corners[21].v, 10);
    EXPECT_EQ(g->corners[21].vt, 0);
    EXPECT_EQ(g->corners[21].vn, 0);
}

// The text cut into pieces at every size from 1 byte (each line its own piece, cuts in the middle
// of lines moving to their ends) gives the same geometry: the counts before each piece resolve
// its negative indices.
TEST(ObjParser, PiecesCutAnywhereStitchTheSame) {
    const std::string text = kGrid;
    const auto whole = read_text(text);
    ASSERT_TRUE(whole);
    for (size_t piece = 1; piece <= text.size(); ++piece) {
        SCOPED_TRACE("piece bytes " + std::to_string(piece));
        const auto cut = read_text(text, piece);
        ASSERT_TRUE(cut);
        expect_same_geometry(*cut, *whole);
    }
}

TEST(ObjParser, CrlfAndAMissingFinalNewlineReadAlike) {
    const std::string lf = kGrid;
    std::string crlf;
    for (char c : lf) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    const auto a = read_text(lf), b = read_text(crlf, 7);
    ASSERT_TRUE(a && b);
    expect_same_geometry(*a, *b);
    for (const std::string& unterminated : {lf.substr(0, lf.size() - 1), crlf.substr(0, crlf.size() - 1),
                                            crlf.substr(0, crlf.size() - 2)}) {
        const auto c = read_text(unterminated, 5);
        ASSERT_TRUE(c) << unterminated.substr(unterminated.size() - 20);
        expect_same_geometry(*c, *a);
    }
}

TEST(ObjParser, MaterialStatementsCountTheFacesBefore) {
    const auto g = read_text("mtllib a.mtl  b\\ c.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nusemtl red  \nf 1 2 3\nf 3 2 1\n"
                             "usemtl\nf 1 2 3\n",
                             9);
    ASSERT_TRUE(g);
    ASSERT_EQ(g->material_statements.size(), 3u);
    EXPECT_TRUE(g->material_statements[0].is_library);
    EXPECT_EQ(g->material_statements[0].text, "a.mtl  b\\ c.mtl");
    EXPECT_EQ(g->material_statements[0].faces_before, 0u);
    EXPECT_FALSE(g->material_statements[1].is_library);
    EXPECT_EQ(g->material_statements[1].text, "red");
    EXPECT_EQ(g->material_statements[1].faces_before, 1u);
    EXPECT_EQ(g->material_statements[2].text, "");
    EXPECT_EQ(g->material_statements[2].faces_before, 3u);
}

TEST(ObjParser, VertexColorsOnlyWhenEveryVertexHasThem) {
    const auto all = read_text("v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 0.5\nf 1 2 3\n", 14);
    ASSERT_TRUE(all);
    ASSERT_EQ(all->colors.size(), 9u);
    EXPECT_FLOAT_EQ(all->colors[8], 0.5f);
    const auto some = read_text("v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0 0 0 0.5\nf 1 2 3\n", 14);
    ASSERT_TRUE(some);
    EXPECT_TRUE(some->colors.empty());
}

// What it leaves to the full path: statements it does not read, values the full path refuses or
// reads in its own way, faces it does not triangulate, indices out of range.
TEST(ObjParser, LeavesTheRestToTheFullPath) {
    const std::string triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    for (const char* rest : {
             "f 1 2 3\rf 1 2 3\n",           // a CR alone: a line end for tinyobjloader only
             "v 1 1 1\nf 1 2 3 4 2\n",       // a pentagon: tinyobjloader's ear clipping
             "f 1 2 3 # comment\n",          // a comment after a statement
             "f 1 2\n",                      // too few corners
             "f 1 2 4\n",                    // out of range
             "f -4 1 2\n",                   // before the first vertex
             "f 0 1 2\n",                    // index 0
             "f +1 2 3\n",                   // a sign tinyobjloader's atoi reads, not the fast reader
             "f 1/ 2 3\n",                   // an empty texcoord
             "f 1/1 2 3\n",                  // no vt at all
             "v nan 0 0\nf 1 2 3\n",         // not finite
             "v 1e999 0 0\nf 1 2 3\n",       // inf for strtod
             "v 0x10 0 0\nf 1 2 3\n",        // hexadecimal: strtod only
             "v 1 2 3 4\nf 1 2 3\n",         // a w
             "vn 1 2\nf 1 2 3\n",            // too few
             "vt 1 2 3 4\nf 1 2 3\n",        // too many
             "v 1e18 0 0\nf 1 2 3\n",        // near kMaxCoordinate
             "v 1 0 0 -1 0 0\nf 1 2 3\n",    // a colour out of range
             "g \nf 1 2 3\n",                // an empty group name (a warning with its line)
             "usemtlred\nf 1 2 3\n",         // tinyobjloader's usemtl prefix
             "l 1 2\nf 1 2 3\n",             // a line
             "vp 0.5\nf 1 2 3\n",            // another statement
             "",                             // no faces
         }) {
        EXPECT_FALSE(read_text(triangle + rest)) << rest;
        EXPECT_FALSE(read_text(triangle + rest, 3)) << rest;
    }
    EXPECT_TRUE(read_text(triangle + "f 1 2 3\n"));
    EXPECT_TRUE(read_text(triangle + "g\nf 1 2 3\n"));  // "g" alone: not a group statement for tinyobjloader
}

// The same errors, with the same lines, as before: load_obj takes the full path for them.
TEST(ObjParser, ErrorsKeepTheirLines) {
    const std::string path = write_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 3\nf 1 2 7\n", "out_of_range.obj");
    try {
        load_obj(path);
        FAIL() << "no InputError";
    } catch (const InputError& e) {
        EXPECT_EQ(e.line(), 6);
        EXPECT_NE(e.message().find("face vertex index 7 is out of range (the file has 3 vertices)"), std::string::npos)
            << e.message();
    }
}

// Numbers in every spelling the fast reader takes come out with tinyobjloader's bits.
TEST(ObjParser, NumbersHaveTheFullPathsBits) {
    std::mt19937 random(7);
    std::string text;
    auto digits = [&](int n) {
        std::string s;
        for (int i = 0; i < n; ++i) s += char('0' + random() % 10);
        return s;
    };
    const char* const signs[] = {"", "-", "+"};
    for (int i = 0; i < 3000; ++i) {
        text += "v";
        for (int c = 0; c < 3; ++c) {
            std::string number = signs[random() % 3];
            switch (random() % 6) {
            case 0: number += digits(1 + random() % 4); break;
            case 1: number += digits(1 + random() % 3) + "." + digits(1 + random() % 9); break;
            case 2: number += '.', number += digits(1 + random() % 12); break;  // appended: GCC 12 PR 105651
            case 3: number += digits(1 + random() % 2) + "."; break;
            case 4: number += digits(1) + "." + digits(6) + (random() % 2 ? "e-" + digits(1 + random() % 2) : "E+" + digits(1)); break;
            default: number += digits(1 + random() % 16) + "." + digits(random() % 17); break;
            }
            text += " " + number;
        }
        text += "\n";
    }
    for (int i = 1; i + 2 <= 3000; i += 3) text += "f " + std::to_string(i) + " " + std::to_string(i + 1) + " " + std::to_string(i + 2) + "\n";
    expect_fast_and_full_agree(write_obj(text, "numbers.obj"));
}

// Quads split along tinyobjloader's diagonal, vertices split where their vt or vn differ,
// normals scaled, partly textured faces, groups and comments: the same model both ways.
TEST(ObjParser, ModelsEqualTheFullPaths) {
    const ObjModel grid = expect_fast_and_full_agree(write_obj(kGrid, "grid.obj"));
    EXPECT_EQ(grid.mesh.triangle_count(), 10u);
    EXPECT_TRUE(grid.normals_from_file);  // every corner names a vn
    std::string crlf;
    for (char c : std::string(kGrid)) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    expect_fast_and_full_agree(write_obj(crlf, "grid_crlf.obj"));
    // Every corner with a normal; colours; no final newline.
    const ObjModel colored = expect_fast_and_full_agree(
        write_obj("v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 1 1 0 0 0 1\nv 0 1 0 1 1 1\nvn 0 0 3\nvn 0 1e-3 1\n"
                  "f 1//1 2//1 3//2 4//2\nf 1//2 3//2 4//1",
                  "colored.obj"));
    EXPECT_TRUE(colored.normals_from_file);
    EXPECT_EQ(colored.mesh.colors.size(), colored.mesh.positions.size());
    EXPECT_EQ(colored.mesh.triangle_count(), 3u);
}

TEST(ObjParser, MaterialsAndWarningsEqualTheFullPaths) {
    write_obj("newmtl red\nKd 1 0 0\nnewmtl green\nKd 0 1 0\nNs 12\n", "two.mtl");
    const std::string text =
        "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
        "f 1 2 3\n"
        "usemtl red\n"        // before its library: not found
        "f 1 2 3\n"
        "mtllib missing.mtl two.mtl\n"
        "usemtl green\nf 1 2 3\nf 3 2 1\n"
        "usemtl red\nusemtl blue\nf 1 2 3\n"
        "mtllib two.mtl\n"    // read before
        "usemtl red\nf 1 3 2\n";
    const ObjModel model = expect_fast_and_full_agree(write_obj(text, "materials.obj"));
    ASSERT_EQ(model.mesh.material_ids.size(), 6u);
    EXPECT_EQ(model.materials[model.mesh.material_ids[2]].name, "green");
    EXPECT_EQ(model.materials[model.mesh.material_ids[5]].name, "red");
    EXPECT_EQ(model.materials[model.mesh.material_ids[0]].name, "default");
    EXPECT_EQ(model.materials[model.mesh.material_ids[4]].name, "default");  // blue: not found
    EXPECT_EQ(model.warnings.size(), 3u);
}

// The file reader's blocks (16 MiB) end at line ends, carrying the rest over to the next: a file
// of several blocks, one of its lines (a comment) longer than a block, reads as the same text in
// memory does.
TEST(ObjParser, FileBlocksCarryLinesOver) {
    std::string text = "# " + std::string(size_t(17) << 20, 'x') + "\n";
    int vertices = 0;
    while (text.size() < (size_t(40) << 20)) {
        text += "v " + std::to_string(vertices % 997) + ".25 -" + std::to_string(vertices % 13) + ".5 0.125\n";
        text += "vt 0." + std::to_string(vertices % 1000) + " 0.5\nvn 0 0 1\n";
        ++vertices;
        if (vertices >= 3) text += "f -3/-3/-3 -2/-2/-2 -1/-1/-1\n";
    }
    text += "f 1/1/1 2/2/2 " + std::to_string(vertices) + "/1/1";  // no final newline
    const std::string path = write_obj(text, "blocks.obj");
    const auto from_file = read_obj_geometry(path);
    const auto from_text = read_text(text);
    ASSERT_TRUE(from_file && from_text);
    EXPECT_EQ(from_file->vertex_count(), size_t(vertices));
    EXPECT_EQ(from_file->face_sizes.size(), size_t(vertices - 2 + 1));
    expect_same_geometry(*from_file, *from_text);
    // The last face's third corner is the last vertex; a relative one in the middle of the file
    // names the three vertices before it.
    EXPECT_EQ(from_file->corners.back().v, vertices - 1);
    const size_t middle = from_file->face_sizes.size() / 2;
    EXPECT_EQ(from_file->corners[3 * middle].v + 1, from_file->corners[3 * middle + 1].v);
    EXPECT_EQ(from_file->corners[3 * middle].vn, from_file->corners[3 * middle].v);
}
