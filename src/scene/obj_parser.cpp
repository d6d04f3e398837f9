#include "scene/obj_parser.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <memory>

#include "core/memory_budget.h"
#include "core/parallel.h"
#include "scene/scene_check.h"

// Compiled with -ffp-contract=off (CMakeLists.txt): the numbers and the quads' diagonals must
// come out as tinyobjloader's library (built without FMA) computes them.

namespace senca {

size_t ObjGeometry::triangle_count() const {
    return corners.size() - 2 * face_sizes.size();  // a face of n corners is n - 2 triangles
}

namespace {

// Values the full path accepts and reads alike, whatever the rounding of the two number readers
// it runs (strtod for its checks, tinyobjloader's own for the values): well inside kMaxCoordinate
// and float's range.
constexpr double kFastLimit = 1e17;
static_assert(kFastLimit < double(kMaxCoordinate) / 2);
// The range the full path allows a vertex colour (obj_loader.cpp).
constexpr float kMaxColor = 1e6f;

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_blank(char c) { return c == ' ' || c == '\t'; }
bool ends_word(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// The digits at p, up to 8 of them, read 8 bytes at a time (the text must have 8 bytes from p):
// their count and value. A byte less '0' is a digit where neither it nor it plus 0x76 has its top
// bit set; the value is summed pairwise as fast_float's parse_eight_digits_unrolled sums it.
inline int eight_digits(const char* p, uint32_t& value) {
    uint64_t bytes;
    std::memcpy(&bytes, p, 8);
    const uint64_t digits = bytes - 0x3030303030303030ull;
    const uint64_t not_digit = (digits | (digits + 0x7676767676767676ull)) & 0x8080808080808080ull;
    const int count = not_digit ? __builtin_ctzll(not_digit) / 8 : 8;
    if (count == 0) return 0;
    // The digits moved to the top bytes, zeros below them, then summed pairwise.
    uint64_t v = digits << (8 * (8 - count));
    v = (v * 10) + (v >> 8);
    v = (((v & 0x000000FF000000FFull) * (100 + (1000000ull << 32))) +
         (((v >> 16) & 0x000000FF000000FFull) * (1 + (10000ull << 32)))) >>
        32;
    value = static_cast<uint32_t>(v);
    return count;
}

// A number at p as tinyobjloader 2.0.0rc10's tryParseDouble computes it (digit by digit in
// double, the exponent through pow(5, e) and ldexp), so that positions keep the bits the renderers
// saw before; p is left after it, which must end the word. Only words strtod reads whole are taken
// ([+-] digits [. digits] [e [+-] digits], a digit before the exponent); the others are for the
// full path.
inline bool read_number(const char*& p, const char* end, double& out) {
    const char* c = p;
    double sign = 1;
    if (c < end && (*c == '+' || *c == '-')) sign = *c++ == '-' ? -1 : 1;
    // The integer part: exact in double up to 15 digits, so summed as an integer there.
    uint64_t integer = 0;
    const char* digits_start = c;
    while (c < end && is_digit(*c) && c - digits_start < 15) integer = integer * 10 + uint64_t(*c++ - '0');
    double mantissa = double(integer);
    while (c < end && is_digit(*c)) {
        mantissa *= 10;
        mantissa += static_cast<int>(*c++ - '0');
    }
    int digits = int(c - digits_start);
    if (c < end && *c == '.') {
        // The decimals found first, then summed in their order: digit k (from 1) times 10^-k,
        // from tinyobjloader's table up to the 7th, std::pow after it.
        const char* decimals = ++c;
        uint32_t unused;
        int count = end - c >= 8 ? eight_digits(c, unused) : 0;
        c += count;
        if (count == 8 || end - c < 8)
            while (c < end && is_digit(*c)) ++c;
        count = int(c - decimals);
        static const double pow_lut[] = {1.0, 0.1, 0.01, 0.001, 0.0001, 0.00001, 0.000001, 0.0000001};
        const int from_table = std::min(count, 7);
        for (int k = 0; k < from_table; ++k) mantissa += static_cast<int>(decimals[k] - '0') * pow_lut[k + 1];
        for (int k = from_table; k < count; ++k) mantissa += static_cast<int>(decimals[k] - '0') * std::pow(10.0, -(k + 1));
        digits += count;
    }
    if (digits == 0) return false;
    int exponent = 0;
    if (c < end && (*c == 'e' || *c == 'E')) {
        ++c;
        int exponent_sign = 1;
        if (c < end && (*c == '+' || *c == '-')) exponent_sign = *c++ == '-' ? -1 : 1;
        int exponent_digits = 0;
        for (; c < end && is_digit(*c); ++c, ++exponent_digits) exponent = exponent * 10 + (*c - '0');
        if (exponent_digits == 0 || exponent_digits > 4) return false;
        exponent *= exponent_sign;
    }
    if (c < end && !ends_word(*c)) return false;
    out = sign * (exponent ? std::ldexp(mantissa * std::pow(5.0, exponent), exponent) : mantissa);
    p = c;
    return true;
}

// A face index: an optional '-' and up to 10 digits, not 0 (the full path explains 0).
inline bool read_index(const char*& p, const char* end, int64_t& out) {
    const bool negative = p < end && *p == '-';
    if (negative) ++p;
    uint32_t eight = 0;
    int count = end - p >= 8 ? eight_digits(p, eight) : 0;
    int64_t value = eight;
    if (count == 8 || count == 0) {  // more digits, or too near the end for 8-byte reads
        const char* start = p;
        for (value = 0; p < end && is_digit(*p) && p - start <= 10; ++p) value = value * 10 + (*p - '0');
        count = int(p - start);
    } else {
        p += count;
    }
    if (count == 0 || count > 10 || value == 0 || value > INT32_MAX) return false;
    out = negative ? -value : value;
    return true;
}

// What one piece of the text (whole lines) holds, parsed.
struct Piece {
    const char* begin = nullptr;
    const char* end = nullptr;

    ObjArray<float> positions, colors, normals, texcoords;
    ObjArray<ObjCorner> corners;
    ObjArray<uint8_t> face_sizes;
    std::vector<ObjMaterialStatement> statements;  // faces_before counts this piece's faces
    size_t vertices_with_color = 0;
    // The bytes of the v, vn, vt and f lines, for the arrays' sizes (GeometryReader::add_block).
    size_t v_bytes = 0, vn_bytes = 0, vt_bytes = 0, f_bytes = 0;
    bool saw_relative_index = false;  // a negative index, resolved against base counts that were not known yet
    bool ok = true;

    int64_t v_base = 0, vt_base = 0, vn_base = 0;  // the counts before this piece

    int64_t v_count() const { return int64_t(positions.size() / 3); }
    int64_t vn_count() const { return int64_t(normals.size() / 3); }
    int64_t vt_count() const { return int64_t(texcoords.size() / 2); }

    // Room for everything `bytes` of text can hold (the shortest lines of each kind: "v 1 2 3",
    // "vn 1 2 3", "vt 1", "f 1 2 3", a corner in 2 bytes), made on the calling thread: arrays
    // that a worker grew would leave their pages in the worker's malloc arena, whose top glibc
    // keeps (malloc_trim included), resident through the render. Pages never written cost only
    // address space.
    void reserve_for(size_t bytes) {
        const size_t lines = bytes / 5 + 1;
        if (corners.capacity() >= bytes / 2 + 1 && texcoords.capacity() >= 2 * lines) return;
        positions.reserve(3 * (bytes / 8 + 1));
        colors.reserve(3 * (bytes / 8 + 1));
        normals.reserve(3 * (bytes / 9 + 1));
        texcoords.reserve(2 * lines);
        corners.reserve(bytes / 2 + 1);
        face_sizes.reserve(bytes / 8 + 1);
    }

    void clear_output() {
        positions.clear(), colors.clear(), normals.clear(), texcoords.clear();
        corners.clear(), face_sizes.clear(), statements.clear();
        vertices_with_color = 0;
        v_bytes = vn_bytes = vt_bytes = f_bytes = 0;
        saw_relative_index = false;
        ok = true;
    }
};

class PieceParser {
public:
    PieceParser(Piece& piece, bool bases_known) : piece_(piece), p_(piece.begin), end_(piece.end), bases_known_(bases_known) {}

    void run() {
        while (p_ < end_) {
            const char* line = p_;
            while (p_ < end_ && is_blank(*p_)) ++p_;
            if (p_ == end_) break;
            if (*p_ == '\n') {
                ++p_;
                continue;
            }
            if (*p_ == '#') {
                if (!skip_rest_of_line()) return fail();
                continue;
            }
            const char* word = p_;
            while (p_ < end_ && !ends_word(*p_)) ++p_;
            if (p_ == word) {  // a blank line ending in CRLF, or a CR alone
                if (!at_line_end()) return fail();
                step_over_line_end();
                continue;
            }
            line_bytes_ = nullptr;
            if (!statement(std::string_view(word, size_t(p_ - word)))) return fail();
            if (!at_line_end()) return fail();
            step_over_line_end();
            if (line_bytes_) *line_bytes_ += size_t(p_ - line);
        }
    }

private:
    void fail() { piece_.ok = false; }

    // The end of a line: LF, CRLF, or the end of the text (a CR there is a blank). A CR alone
    // elsewhere ends a line for tinyobjloader but not for the full path's checks: not taken.
    bool at_line_end() const {
        if (p_ == end_ || *p_ == '\n') return true;
        return *p_ == '\r' && (p_ + 1 == end_ || p_[1] == '\n');
    }
    void step_over_line_end() {
        if (p_ < end_ && *p_ == '\r') ++p_;
        if (p_ < end_ && *p_ == '\n') ++p_;
    }
    void skip_blanks() {
        while (p_ < end_ && is_blank(*p_)) ++p_;
    }
    // To the end of the line (left at its line end), refusing a CR alone on the way: a CR may
    // only end the line, before its LF or at the end of the text.
    bool skip_rest_of_line() {
        const char* newline = static_cast<const char*>(std::memchr(p_, '\n', size_t(end_ - p_)));
        const char* stop = newline ? newline : end_;
        const char* cr = static_cast<const char*>(std::memchr(p_, '\r', size_t(stop - p_)));
        if (cr && cr + 1 != stop) return false;
        p_ = stop;
        return true;
    }
    // The rest of the line as text, without its line end; false where it holds a NUL or a CR alone.
    bool rest_of_line(std::string& text) {
        const char* start = p_;
        if (!skip_rest_of_line()) return false;
        const char* stop = p_;
        if (stop > start && stop[-1] == '\r') --stop;
        if (std::memchr(start, '\0', size_t(stop - start))) return false;  // tinyobjloader would stop there
        text.assign(start, stop);
        return true;
    }

    // Up to `most` numbers to the end of the line; their count, or -1 where one is not taken.
    int numbers(double* values, int most) {
        int n = 0;
        for (;;) {
            skip_blanks();
            if (at_line_end()) return n;
            if (n == most || !read_number(p_, end_, values[n])) return -1;
            ++n;
        }
    }

    static bool usable(double value, float& out) {
        if (!(std::abs(value) <= kFastLimit)) return false;  // NaN too
        out = static_cast<float>(value);
        return true;
    }

    // One corner's index, resolved; false where it is not taken (or a negative one falls before 1).
    bool resolve(int64_t index, int64_t count_here, int64_t base, int32_t& out) {
        int64_t resolved;
        if (index > 0) {
            resolved = index - 1;
        } else {
            resolved = base + count_here + index;  // negative: relative to the last one defined
            if (!bases_known_) piece_.saw_relative_index = true;
            else if (resolved < 0) return false;
        }
        if (resolved > INT32_MAX) return false;
        out = static_cast<int32_t>(resolved);
        return true;
    }

    bool face() {
        ObjCorner corners[4];
        int n = 0;
        for (;;) {
            skip_blanks();
            if (at_line_end()) break;
            if (n == 4) return false;  // a larger polygon: tinyobjloader's ear clipping, on the full path
            ObjCorner& corner = corners[n++];
            corner = {-1, -1, -1};
            int64_t index;
            if (!read_index(p_, end_, index) || !resolve(index, piece_.v_count(), piece_.v_base, corner.v)) return false;
            if (p_ < end_ && *p_ == '/') {
                ++p_;
                if (p_ < end_ && *p_ == '/') {
                    ++p_;
                    if (!read_index(p_, end_, index) || !resolve(index, piece_.vn_count(), piece_.vn_base, corner.vn))
                        return false;
                } else {
                    if (!read_index(p_, end_, index) || !resolve(index, piece_.vt_count(), piece_.vt_base, corner.vt))
                        return false;
                    if (p_ < end_ && *p_ == '/') {
                        ++p_;
                        if (!read_index(p_, end_, index) ||
                            !resolve(index, piece_.vn_count(), piece_.vn_base, corner.vn))
                            return false;
                    }
                }
            }
            if (p_ < end_ && !ends_word(*p_)) return false;
        }
        if (n < 3) return false;
        piece_.corners.insert(piece_.corners.end(), corners, corners + n);
        piece_.face_sizes.push_back(static_cast<uint8_t>(n));
        return true;
    }

    bool statement(std::string_view keyword) {
        double values[7];
        float f[7];
        if (keyword == "f") {
            line_bytes_ = &piece_.f_bytes;
            return face();
        }
        if (keyword == "v") {
            line_bytes_ = &piece_.v_bytes;
            // x y z, or x y z r g b (the vertex colour extension)
            const int n = numbers(values, 6);
            if (n != 3 && n != 6) return false;
            for (int i = 0; i < n; ++i)
                if (!usable(values[i], f[i])) return false;
            piece_.positions.insert(piece_.positions.end(), f, f + 3);
            if (n == 6) {
                for (int i = 3; i < 6; ++i)
                    if (!(f[i] >= 0 && f[i] <= kMaxColor)) return false;  // the full path's message
                // Kept while every vertex so far has one (only then are they used).
                if (piece_.vertices_with_color + 1 == size_t(piece_.v_count()))
                    piece_.colors.insert(piece_.colors.end(), f + 3, f + 6);
                ++piece_.vertices_with_color;
            }
            return true;
        }
        if (keyword == "vn") {
            line_bytes_ = &piece_.vn_bytes;
            if (numbers(values, 3) != 3) return false;
            for (int i = 0; i < 3; ++i)
                if (!usable(values[i], f[i])) return false;
            piece_.normals.insert(piece_.normals.end(), f, f + 3);
            return true;
        }
        if (keyword == "vt") {
            // vt u [v [w]]: v defaults to 0; w is not used.
            line_bytes_ = &piece_.vt_bytes;
            const int n = numbers(values, 3);
            if (n < 1) return false;
            for (int i = 0; i < n; ++i)
                if (!usable(values[i], f[i])) return false;
            piece_.texcoords.push_back(f[0]);
            piece_.texcoords.push_back(n > 1 ? f[1] : 0.0f);
            return true;
        }
        if (keyword == "usemtl") {
            // tinyobjloader's name: the next word (empty where there is none).
            skip_blanks();
            const char* name = p_;
            while (p_ < end_ && !ends_word(*p_)) ++p_;
            ObjMaterialStatement s{piece_.face_sizes.size(), false, std::string(name, p_)};
            if (s.text.find('\0') != std::string::npos) return false;
            if (!skip_rest_of_line()) return false;
            piece_.statements.push_back(std::move(s));
            return true;
        }
        if (keyword == "mtllib") {
            if (at_line_end()) return true;  // tinyobjloader needs a blank after the keyword,
            if (*p_ == '\r') return false;
            ++p_;  // which is not part of the names
            ObjMaterialStatement s{piece_.face_sizes.size(), true, {}};
            if (!rest_of_line(s.text)) return false;
            piece_.statements.push_back(std::move(s));
            return true;
        }
        if (keyword == "g") {
            // "g" and blanks alone: tinyobjloader warns of an empty group name, with the line.
            if (!at_line_end()) {
                skip_blanks();
                if (at_line_end() || *p_ == '\0') return false;
            }
            return skip_rest_of_line();
        }
        if (keyword == "o" || keyword == "s") return skip_rest_of_line();  // groups and smoothing: one mesh
        return false;
    }

    Piece& piece_;
    size_t* line_bytes_ = nullptr;  // the counter of the current line's kind
    const char* p_;
    const char* end_;
    bool bases_known_;
};

// Makes room in `to` for `incoming` more elements: where it must grow, to the predicted final
// size where that is larger, so that the arrays are not copied to larger ones again and again.
template <class T>
void make_room(ObjArray<T>& to, size_t incoming, double predicted_total) {
    const size_t needed = to.size() + incoming;
    if (needed > to.capacity()) to.reserve(std::max(needed, static_cast<size_t>(predicted_total)));
}

// Feeds blocks of whole lines, in order, into one ObjGeometry.
class GeometryReader {
public:
    GeometryReader(size_t total_bytes, size_t piece_bytes) : total_bytes_(total_bytes), piece_bytes_(piece_bytes) {}

    // [begin, end) is whole lines (the last block may end without a line end). False where the
    // fast reader gives up.
    bool add_block(const char* begin, const char* end) {
        // The pieces' arrays are kept from block to block (cleared, not freed): no regrowth.
        std::vector<Piece>& pieces = pieces_;
        size_t count = 0;
        for (const char* p = begin; p < end; ++count) {
            const char* cut = p + std::min(piece_bytes_, size_t(end - p));
            if (cut < end) {
                const char* newline = static_cast<const char*>(std::memchr(cut, '\n', size_t(end - cut)));
                cut = newline ? newline + 1 : end;
            }
            if (count == pieces.size()) pieces.emplace_back();
            pieces[count].clear_output();
            pieces[count].reserve_for(size_t(cut - p));
            pieces[count].begin = p;
            pieces[count].end = cut;
            p = cut;
        }
        pieces.resize(count);
        parallel::parallel_for(size_t(0), pieces.size(), [&](size_t i) { PieceParser(pieces[i], false).run(); });

        // The counts before each piece; pieces with negative indices are read again with them.
        int64_t v = geometry_.vertex_count(), vn = geometry_.normals.size() / 3, vt = geometry_.texcoords.size() / 2;
        bool again = false;
        for (Piece& piece : pieces) {
            if (!piece.ok) return false;
            piece.v_base = v, piece.vn_base = vn, piece.vt_base = vt;
            v += piece.v_count(), vn += piece.vn_count(), vt += piece.vt_count();
            again = again || piece.saw_relative_index;
        }
        if (again)
            parallel::parallel_for(size_t(0), pieces.size(), [&](size_t i) {
                if (pieces[i].saw_relative_index) {
                    pieces[i].clear_output();
                    PieceParser(pieces[i], true).run();
                }
            });

        bytes_done_ += size_t(end - begin);
        for (const Piece& piece : pieces) {
            v_bytes_ += piece.v_bytes, vn_bytes_ += piece.vn_bytes, vt_bytes_ += piece.vt_bytes, f_bytes_ += piece.f_bytes;
        }
        // Each array's size were the rest of the file lines of its kind, of the length seen so
        // far: an upper bound for the usual files (vertices first, then faces), and reserving
        // more than is used costs address space only (untouched pages are not resident).
        const double remaining = double(total_bytes_ > bytes_done_ ? total_bytes_ - bytes_done_ : 0);
        auto predicted = [&](size_t size_so_far, size_t incoming, size_t line_bytes) {
            const double size = double(size_so_far + incoming);
            return line_bytes > 0 ? size + 1.05 * remaining * size / double(line_bytes) : size;  // 5 % for longer lines
        };
        size_t faces = geometry_.face_sizes.size(), corners = geometry_.corners.size();
        for (const Piece& piece : pieces) {
            if (!piece.ok) return false;
            faces += piece.face_sizes.size();
            corners += piece.corners.size();
        }
        // The triangles so far against the memory budget before they are kept; over it, the full
        // path counts them all and says so.
        if (over_memory_budget(int64_t(corners - 2 * faces) * kBytesPerTriangle, "", "")) return false;

        // Room for the whole block first (each array grown at most once), then each piece
        // copied to its place on all threads (so the threads touch the new pages).
        struct Offsets {
            size_t positions = 0, colors = 0, normals = 0, texcoords = 0, corners = 0, faces = 0;
        };
        std::vector<Offsets> at(pieces.size() + 1);
        at[0] = {geometry_.positions.size(), geometry_.colors.size(), geometry_.normals.size(),
                 geometry_.texcoords.size(), geometry_.corners.size(), geometry_.face_sizes.size()};
        bool colored = all_colored_;  // colours stay while every vertex has them
        for (size_t i = 0; i < pieces.size(); ++i) {
            const Piece& piece = pieces[i];
            colored = colored && piece.vertices_with_color == size_t(piece.v_count());
            at[i + 1] = {at[i].positions + piece.positions.size(), at[i].colors + piece.colors.size(),
                         at[i].normals + piece.normals.size(),     at[i].texcoords + piece.texcoords.size(),
                         at[i].corners + piece.corners.size(),     at[i].faces + piece.face_sizes.size()};
        }
        const Offsets& total = at.back();
        auto grow = [&](auto& array, size_t size, size_t line_bytes) {
            make_room(array, size - array.size(), predicted(array.size(), size - array.size(), line_bytes));
            array.resize(size);  // not written here: DefaultInitAllocator
        };
        grow(geometry_.positions, total.positions, v_bytes_);
        if (colored) grow(geometry_.colors, total.colors, v_bytes_);
        else all_colored_ = false, geometry_.colors = {};
        grow(geometry_.normals, total.normals, vn_bytes_);
        grow(geometry_.texcoords, total.texcoords, vt_bytes_);
        grow(geometry_.corners, total.corners, f_bytes_);
        grow(geometry_.face_sizes, total.faces, f_bytes_);
        parallel::parallel_for(size_t(0), pieces.size(), [&](size_t i) {
            const Piece& piece = pieces[i];
            std::copy(piece.positions.begin(), piece.positions.end(), geometry_.positions.begin() + ptrdiff_t(at[i].positions));
            if (colored) std::copy(piece.colors.begin(), piece.colors.end(), geometry_.colors.begin() + ptrdiff_t(at[i].colors));
            std::copy(piece.normals.begin(), piece.normals.end(), geometry_.normals.begin() + ptrdiff_t(at[i].normals));
            std::copy(piece.texcoords.begin(), piece.texcoords.end(), geometry_.texcoords.begin() + ptrdiff_t(at[i].texcoords));
            std::copy(piece.corners.begin(), piece.corners.end(), geometry_.corners.begin() + ptrdiff_t(at[i].corners));
            std::copy(piece.face_sizes.begin(), piece.face_sizes.end(), geometry_.face_sizes.begin() + ptrdiff_t(at[i].faces));
        });
        for (size_t i = 0; i < pieces.size(); ++i) {
            for (ObjMaterialStatement& s : pieces[i].statements) {
                s.faces_before += at[i].faces;
                geometry_.material_statements.push_back(std::move(s));
            }
            pieces[i].clear_output();
        }
        return true;
    }

    // The geometry, once every corner names a vertex, texture coordinate and normal that exist.
    std::optional<ObjGeometry> finish() {
        if (geometry_.face_sizes.empty()) return std::nullopt;  // the full path says there are no faces
        const int64_t v = geometry_.vertex_count(), vt = geometry_.texcoords.size() / 2, vn = geometry_.normals.size() / 3;
        // The ranges, and what the model asks of every corner (without branches, on all threads).
        std::atomic<bool> in_range = true, every_vn = true, some_vt = false;
        const ObjCorner* corners = geometry_.corners.data();
        parallel::parallel_for(tbb::blocked_range<size_t>(0, geometry_.corners.size(), 1 << 16),
                               [&](const tbb::blocked_range<size_t>& range) {
                                   bool ok = true, has_vn = true, has_vt = false;
                                   for (size_t i = range.begin(); i != range.end(); ++i) {
                                       const ObjCorner& c = corners[i];
                                       ok &= (c.v >= 0) & (c.v < v) & (c.vt >= -1) & (c.vt < vt) & (c.vn >= -1) & (c.vn < vn);
                                       has_vn &= c.vn >= 0;
                                       has_vt |= c.vt >= 0;
                                   }
                                   if (!ok) in_range.store(false, std::memory_order_relaxed);
                                   if (!has_vn) every_vn.store(false, std::memory_order_relaxed);
                                   if (has_vt) some_vt.store(true, std::memory_order_relaxed);
                               });
        geometry_.every_corner_has_vn = every_vn;
        geometry_.some_corner_has_vt = some_vt;
        if (!in_range) return std::nullopt;  // the full path names the line
        return std::move(geometry_);
    }

private:
    size_t total_bytes_, piece_bytes_;
    size_t bytes_done_ = 0;
    size_t v_bytes_ = 0, vn_bytes_ = 0, vt_bytes_ = 0, f_bytes_ = 0;  // of the lines so far, by kind
    bool all_colored_ = true;
    std::vector<Piece> pieces_;
    ObjGeometry geometry_;
};

// Text is read in blocks of this size (or more, for a longer line) and cut into pieces of about
// kPieceBytes for the threads.
constexpr size_t kBlockBytes = size_t(16) << 20;
constexpr size_t kPieceBytes = size_t(1) << 20;

// Closes a file descriptor at scope exit.
struct FileDescriptor {
    int fd;
    ~FileDescriptor() {
        if (fd >= 0) ::close(fd);
    }
};

}  // namespace

std::optional<ObjGeometry> read_obj_geometry(const std::string& path) {
    FileDescriptor file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
    if (file.fd < 0) return std::nullopt;
    const off_t size = ::lseek(file.fd, 0, SEEK_END);
    if (size < 0 || ::lseek(file.fd, 0, SEEK_SET) != 0) return std::nullopt;
#ifdef POSIX_FADV_SEQUENTIAL
    ::posix_fadvise(file.fd, 0, 0, POSIX_FADV_SEQUENTIAL);
#endif
    GeometryReader reader(size_t(size), kPieceBytes);
    // One block at a time, so the text is never all in memory: [0, filled) holds the bytes read
    // and not yet parsed, which start at a line. A small file's block is its size, and the
    // buffer is not zeroed (read() fills what is used).
    const size_t block = std::clamp(size_t(size), size_t(1), kBlockBytes);
    ObjArray<char> buffer(block);
    size_t filled = 0;
    for (bool at_end = false; !at_end;) {
        if (buffer.size() - filled < block / 2 + 1) buffer.resize(filled + block);
        const ssize_t got = ::read(file.fd, buffer.data() + filled, buffer.size() - filled);
        if (got < 0) return std::nullopt;
        filled += size_t(got);
        at_end = got == 0;
        size_t whole = filled;  // the bytes up to the last line end
        if (!at_end) {
            const char* last_newline = static_cast<const char*>(::memrchr(buffer.data(), '\n', filled));
            if (!last_newline) continue;  // a line longer than the buffer: read on
            whole = size_t(last_newline - buffer.data()) + 1;
        }
        if (whole > 0 && !reader.add_block(buffer.data(), buffer.data() + whole)) return std::nullopt;
        std::memmove(buffer.data(), buffer.data() + whole, filled - whole);
        filled -= whole;
    }
    return reader.finish();
}

std::optional<ObjGeometry> read_obj_geometry_text(const char* text, size_t size, size_t piece_bytes) {
    GeometryReader reader(size, std::max<size_t>(piece_bytes, 1));
    if (size > 0 && !reader.add_block(text, text + size)) return std::nullopt;
    return reader.finish();
}

bool quad_splits_along_02(const float* p0, const float* p1, const float* p2, const float* p3) {
    // tinyobjloader 2.0.0rc10, exportGroupsToShape: the squared diagonals, in its real_t (float).
    const float e02x = p2[0] - p0[0], e02y = p2[1] - p0[1], e02z = p2[2] - p0[2];
    const float e13x = p3[0] - p1[0], e13y = p3[1] - p1[1], e13z = p3[2] - p1[2];
    const float sqr02 = e02x * e02x + e02y * e02y + e02z * e02z;
    const float sqr13 = e13x * e13x + e13y * e13y + e13z * e13z;
    return sqr02 < sqr13;
}

}  // namespace senca
