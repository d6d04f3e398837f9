// senca's SIMD vocabulary. FloatLanes: eight shading points at once (sixteen with AVX-512), what
// the lighting formulas are written in, so the one copy of each formula runs on a single float
// (tests, flat shading) and on SIMD lanes (Gouraud vertices, Phong samples). NativeInts and
// NativeFloats: one register of the target, what the rasterizer's coverage and setup code is
// written in (raster/small_triangle.h), with its gathers and lane tests.
#pragma once

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

namespace senca {

#if defined(__AVX512F__)
constexpr int kLanes = 16;  // one AVX-512 register
#else
constexpr int kLanes = 8;
#endif
// GCC/Clang vector extensions: the compiler maps them onto the target's SIMD registers
// (two SSE registers each on baseline x86-64, one AVX or AVX-512 register where available).
typedef float FloatLanes __attribute__((vector_size(kLanes * sizeof(float))));
typedef int32_t MaskLanes __attribute__((vector_size(kLanes * sizeof(int32_t))));

// One register of the target, for integer and coverage code that must stay in whole registers
// (GCC lowers a vector comparison wider than the hardware's to scalar code): four lanes on
// baseline x86-64, eight with AVX2, sixteen with AVX-512. (With AVX2 and AVX-512 these are the
// same types as MaskLanes and FloatLanes.)
#if defined(__AVX512F__)
constexpr int kNativeLanes = 16;
#elif defined(__AVX2__)
constexpr int kNativeLanes = 8;
#else
constexpr int kNativeLanes = 4;
#endif
typedef int32_t NativeInts __attribute__((vector_size(kNativeLanes * sizeof(int32_t))));
typedef float NativeFloats __attribute__((vector_size(kNativeLanes * sizeof(float))));

// The mask type of a scalar type: bool for float, MaskLanes for FloatLanes.
template <class F>
struct MaskOf;
template <>
struct MaskOf<float> {
    using type = bool;
};
template <>
struct MaskOf<FloatLanes> {
    using type = MaskLanes;
};
template <class F>
using Mask = typename MaskOf<F>::type;

inline float select(bool m, float a, float b) { return m ? a : b; }
inline FloatLanes select(MaskLanes m, FloatLanes a, FloatLanes b) { return m ? a : b; }
inline float max_of(float a, float b) { return std::max(a, b); }
inline FloatLanes max_of(FloatLanes a, FloatLanes b) { return a > b ? a : b; }
inline float min_of(float a, float b) { return std::min(a, b); }
inline FloatLanes min_of(FloatLanes a, FloatLanes b) { return a < b ? a : b; }
inline float square_root(float a) { return std::sqrt(a); }
inline FloatLanes square_root(FloatLanes a) {
    FloatLanes r{};
    for (int i = 0; i < kLanes; ++i) r[i] = __builtin_sqrtf(a[i]);
    return r;
}
inline bool any(bool m) { return m; }
inline bool any(MaskLanes m) {
#if defined(__AVX512F__)
    return _mm512_test_epi32_mask(__m512i(m), __m512i(m)) != 0;
#elif defined(__AVX2__)
    return !_mm256_testz_si256(__m256i(m), __m256i(m));  // one test of the whole register
#else
    uint64_t words[kLanes / 2];
    __builtin_memcpy(words, &m, sizeof m);  // OR-reduce the lanes without a branch per lane
    uint64_t all = 0;
    for (uint64_t w : words) all |= w;
    return all != 0;
#endif
}
// Rounds to the nearest integer, ties to even (the default rounding mode), like lrint; one
// conversion instruction per register. Out of range (or NaN) gives INT32_MIN, as the
// instruction does (the callers keep their values in range).
inline int32_t round_to_int(float a) { return int32_t(std::lrint(a)); }
inline MaskLanes round_to_int(FloatLanes a) {
#if defined(__AVX512F__)
    // (The zero-masked form with every lane selected: GCC 12's plain form warns of its
    // deliberately undefined pass-through operand.)
    return MaskLanes(_mm512_maskz_cvtps_epi32(__mmask16(0xffff), __m512(a)));
#elif defined(__AVX__)
    return MaskLanes(_mm256_cvtps_epi32(__m256(a)));
#else
    MaskLanes r;
    for (int half = 0; half < 2; ++half) {
        __m128 part;
        __builtin_memcpy(&part, reinterpret_cast<const char*>(&a) + 16 * half, 16);
        const __m128i rounded = _mm_cvtps_epi32(part);
        __builtin_memcpy(reinterpret_cast<char*>(&r) + 16 * half, &rounded, 16);
    }
    return r;
#endif
}
inline float splat(float v, float) { return v; }
inline FloatLanes splat(float v, FloatLanes) { return FloatLanes{} + v; }

// x^e for x in [0, 1]: by repeated squaring when e is a whole number up to 128 (OpenGL's
// range for exponents and shininesses, which are usually whole; the relative error grows to
// at most about e ulps, 8e-6 at 128, and it is several times faster), otherwise pow.
// power(x, 0) = 1, as pow(0, 0) = 1.
template <class F>
inline F power(F x, float e) {
    if (e >= 0.0f && e <= 128.0f && e == float(int(e))) {
        unsigned n = unsigned(e);
        F result = splat(1.0f, x), base = x;
        while (n) {
            if (n & 1u) result *= base;
            base *= base;
            n >>= 1;
        }
        return result;
    }
    if constexpr (std::is_same_v<F, float>) {
        return std::pow(x, e);
    } else {
        F r{};
        for (int i = 0; i < kLanes; ++i) r[i] = std::pow(x[i], e);
        return r;
    }
}

// A 3-vector of F: Vec3 for F = float, kLanes of them for F = FloatLanes.
template <class F>
struct Vec3Of {
    F x, y, z;
};
template <class F>
inline Vec3Of<F> operator+(const Vec3Of<F>& a, const Vec3Of<F>& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class F>
inline Vec3Of<F> operator-(const Vec3Of<F>& a, const Vec3Of<F>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class F>
inline Vec3Of<F> operator-(const Vec3Of<F>& a) { return {-a.x, -a.y, -a.z}; }
template <class F>
inline Vec3Of<F> operator*(const Vec3Of<F>& a, F s) { return {a.x * s, a.y * s, a.z * s}; }
template <class F>
inline F dot(const Vec3Of<F>& a, const Vec3Of<F>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
// Unit vector along a; the zero vector stays zero.
template <class F>
inline Vec3Of<F> normalize(const Vec3Of<F>& a) {
    F len = square_root(dot(a, a));
    F inv = select(len > 0.0f, 1.0f / len, splat(0.0f, len));
    return a * inv;
}

// kLanes consecutive 3- or 4-float records (Vec3, Vec4, a screen vertex) to and from one
// lanes vector per component, by two-register shuffles (a few per vector) instead of a
// scalar insert or extract per float. The shuffle masks are compile-time constants, so the
// compiler picks the target's own permutes for each (a mask read from memory costs a general
// two-register permute per shuffle: on AVX2 several instructions each).
// deinterleave: component c of record l is float 3l + c of three consecutive vectors,
// taken from the first two, then the third; interleave the other way round.
template <class Lane, size_t... I>
constexpr MaskLanes lane_mask(Lane lane, std::index_sequence<I...>) {
    return MaskLanes{int32_t(lane(int(I)))...};
}
template <class Lane>
constexpr MaskLanes lane_mask(Lane lane) {
    return lane_mask(lane, std::make_index_sequence<kLanes>{});
}
namespace interleave {
constexpr int K = kLanes;
// Three vectors to component c.
template <int c>
constexpr MaskLanes from3_first = lane_mask([](int l) { return 3 * l + c < 2 * K ? 3 * l + c : 0; });
template <int c>
constexpr MaskLanes from3_second = lane_mask([](int l) { return 3 * l + c < 2 * K ? l : K + 3 * l + c - 2 * K; });
// x, y (first), then z, to vector v of three.
template <int v>
constexpr MaskLanes to3_first = lane_mask([](int i) {
    const int j = v * K + i, c = j % 3, record = j / 3;
    return c == 0 ? record : c == 1 ? K + record : 0;
});
template <int v>
constexpr MaskLanes to3_second = lane_mask([](int i) {
    const int j = v * K + i, c = j % 3, record = j / 3;
    return c == 2 ? K + record : i;
});
// x, y / z, w, then the pick, to vector v of four.
template <int v>
constexpr MaskLanes to4_low = lane_mask([](int i) { return (v * K + i) % 4 == 0 ? (v * K + i) / 4 : K + (v * K + i) / 4; });
template <int v>
constexpr MaskLanes to4_high = lane_mask([](int i) { return (v * K + i) % 4 == 2 ? (v * K + i) / 4 : K + (v * K + i) / 4; });
template <int v>
constexpr MaskLanes to4_pick = lane_mask([](int i) { return (v * K + i) % 4 < 2 ? i : K + i; });
}  // namespace interleave
// Lane i of the result is lane mask[i] of a and b's concatenation: GCC's __builtin_shuffle;
// clang (the fuzz build) has no shuffle by run-time indices, so there a loop does it.
inline FloatLanes shuffle_lanes(FloatLanes a, FloatLanes b, MaskLanes mask) {
#if defined(__clang__)
    FloatLanes r;
    for (int i = 0; i < kLanes; ++i) {
        const int j = mask[i] & (2 * kLanes - 1);
        r[i] = j < kLanes ? a[j] : b[j - kLanes];
    }
    return r;
#else
    return __builtin_shuffle(a, b, mask);
#endif
}
// Records from at (3 kLanes floats) as x, y, z lanes.
inline Vec3Of<FloatLanes> load_interleaved3(const float* at) {
    using namespace interleave;
    FloatLanes v[3];
    __builtin_memcpy(v, at, sizeof v);
    return {shuffle_lanes(shuffle_lanes(v[0], v[1], from3_first<0>), v[2], from3_second<0>),
            shuffle_lanes(shuffle_lanes(v[0], v[1], from3_first<1>), v[2], from3_second<1>),
            shuffle_lanes(shuffle_lanes(v[0], v[1], from3_first<2>), v[2], from3_second<2>)};
}
// x, y, z lanes as kLanes records of 3 floats at at.
inline void store_interleaved3(const Vec3Of<FloatLanes>& r, float* at) {
    using namespace interleave;
    const FloatLanes v[3] = {shuffle_lanes(shuffle_lanes(r.x, r.y, to3_first<0>), r.z, to3_second<0>),
                             shuffle_lanes(shuffle_lanes(r.x, r.y, to3_first<1>), r.z, to3_second<1>),
                             shuffle_lanes(shuffle_lanes(r.x, r.y, to3_first<2>), r.z, to3_second<2>)};
    __builtin_memcpy(at, v, sizeof v);
}
// x, y, z, w lanes as kLanes records of 4 floats (or float-sized values) at at.
inline void store_interleaved4(FloatLanes x, FloatLanes y, FloatLanes z, FloatLanes w, void* at) {
    using namespace interleave;
    const FloatLanes v[4] = {
        shuffle_lanes(shuffle_lanes(x, y, to4_low<0>), shuffle_lanes(z, w, to4_high<0>), to4_pick<0>),
        shuffle_lanes(shuffle_lanes(x, y, to4_low<1>), shuffle_lanes(z, w, to4_high<1>), to4_pick<1>),
        shuffle_lanes(shuffle_lanes(x, y, to4_low<2>), shuffle_lanes(z, w, to4_high<2>), to4_pick<2>),
        shuffle_lanes(shuffle_lanes(x, y, to4_low<3>), shuffle_lanes(z, w, to4_high<3>), to4_pick<3>)};
    __builtin_memcpy(at, v, sizeof v);
}

// Whether any lane of a native mask is set.
inline bool any_lane(const NativeInts& mask) {
#if defined(__AVX512F__)
    return _mm512_test_epi32_mask(__m512i(mask), __m512i(mask)) != 0;
#elif defined(__AVX2__)
    return !_mm256_testz_si256(__m256i(mask), __m256i(mask));
#else
    return _mm_movemask_epi8(__m128i(mask)) != 0;
#endif
}

// Bit l set where lane l of a native mask is.
inline uint32_t lane_bits(const NativeInts& mask) {
#if defined(__AVX512F__)
    return _mm512_test_epi32_mask(__m512i(mask), __m512i(mask));
#elif defined(__AVX2__)
    return uint32_t(_mm256_movemask_ps(_mm256_castsi256_ps(__m256i(mask))));
#else
    return uint32_t(_mm_movemask_ps(_mm_castsi128_ps(__m128i(mask))));
#endif
}

// Whether every lane of a mask is set.
inline bool all_lanes(const MaskLanes& mask) {
    NativeInts parts[kLanes / kNativeLanes];
    __builtin_memcpy(parts, &mask, sizeof parts);
    bool all = true;
    for (const NativeInts& part : parts) all = all && lane_bits(part) == (1u << kNativeLanes) - 1;
    return all;
}

// Lane l = base[index[l]] (a gather: one instruction where the target has one; in the masked
// form with every lane selected, as GCC 12 warns of the plain form's undefined operand).
inline NativeInts gather_lanes(const int32_t* base, const NativeInts& index) {
#if defined(__AVX512F__)
    return NativeInts(_mm512_mask_i32gather_epi32(_mm512_setzero_si512(), __mmask16(0xffff), __m512i(index), base, 4));
#elif defined(__AVX2__)
    return NativeInts(
        _mm256_mask_i32gather_epi32(_mm256_setzero_si256(), base, __m256i(index), _mm256_set1_epi32(-1), 4));
#else
    NativeInts lanes;
    for (int l = 0; l < kNativeLanes; ++l) lanes[l] = base[index[l]];
    return lanes;
#endif
}
// Lane l = base[index[l]] for bytes; reads up to 3 bytes past each, so the array needs 3
// bytes of padding after its last entry.
inline NativeInts gather_bytes(const uint8_t* base, const NativeInts& index) {
#if defined(__AVX512F__)
    return NativeInts(_mm512_mask_i32gather_epi32(_mm512_setzero_si512(), __mmask16(0xffff), __m512i(index), base, 1)) &
           0xff;
#elif defined(__AVX2__)
    return NativeInts(_mm256_mask_i32gather_epi32(_mm256_setzero_si256(), reinterpret_cast<const int*>(base),
                                                __m256i(index), _mm256_set1_epi32(-1), 1)) &
           0xff;
#else
    NativeInts lanes;
    for (int l = 0; l < kNativeLanes; ++l) lanes[l] = base[index[l]];
    return lanes;
#endif
}

// The four 32-bit fields of kNativeLanes 16-byte records: record l starts at
// base + 4 * index[l * stride], and field f of it lands on lane l of field[f]. With AVX2 and
// SSE, one 16-byte load per record and a 4 x 4 transpose (unpacks), which costs a fraction of
// four gathers on processors whose gathers are slow (AMD's up to Zen 3: about a dozen
// micro-ops each); with AVX-512, four gathers.
inline void load_records4(const int32_t* base, const uint32_t* index, int stride, NativeInts field[4]) {
#if defined(__AVX512F__)
    NativeInts at;
    for (int l = 0; l < kNativeLanes; ++l) at[l] = int32_t(4 * index[size_t(l) * size_t(stride)]);
    for (int f = 0; f < 4; ++f) field[f] = gather_lanes(base + f, at);
#else
    auto record = [&](int l) {
        return _mm_loadu_si128(reinterpret_cast<const __m128i*>(base + 4 * size_t(index[size_t(l) * size_t(stride)])));
    };
#if defined(__AVX2__)
    // r[l] = record l | record l + 4, so the 128-bit halves transpose on their own; xy01 holds
    // fields 0 and 1 of records 0 and 1 interleaved, and so on.
    __m256i r[4];
    for (int l = 0; l < 4; ++l) r[l] = _mm256_inserti128_si256(_mm256_castsi128_si256(record(l)), record(l + 4), 1);
    const __m256i xy01 = _mm256_unpacklo_epi32(r[0], r[1]), zw01 = _mm256_unpackhi_epi32(r[0], r[1]);
    const __m256i xy23 = _mm256_unpacklo_epi32(r[2], r[3]), zw23 = _mm256_unpackhi_epi32(r[2], r[3]);
    field[0] = NativeInts(_mm256_unpacklo_epi64(xy01, xy23));
    field[1] = NativeInts(_mm256_unpackhi_epi64(xy01, xy23));
    field[2] = NativeInts(_mm256_unpacklo_epi64(zw01, zw23));
    field[3] = NativeInts(_mm256_unpackhi_epi64(zw01, zw23));
#else
    const __m128i r0 = record(0), r1 = record(1), r2 = record(2), r3 = record(3);
    const __m128i xy01 = _mm_unpacklo_epi32(r0, r1), zw01 = _mm_unpackhi_epi32(r0, r1);
    const __m128i xy23 = _mm_unpacklo_epi32(r2, r3), zw23 = _mm_unpackhi_epi32(r2, r3);
    field[0] = NativeInts(_mm_unpacklo_epi64(xy01, xy23));
    field[1] = NativeInts(_mm_unpackhi_epi64(xy01, xy23));
    field[2] = NativeInts(_mm_unpacklo_epi64(zw01, zw23));
    field[3] = NativeInts(_mm_unpackhi_epi64(zw01, zw23));
#endif
#endif
}


// The inverse of load_records4: field f's lane l to 32-bit word f of record l, which starts at
// base + l * stride (in int32s). With AVX2 and SSE a 4 x 4 transpose (unpacks) and one
// 16-byte store per record, instead of an extract and a store per word; with AVX-512 word by
// word. A reader of a record loads it in 16-byte pieces or smaller: a wider load could not
// take its bytes from these pending stores.
inline void store_records4(const NativeInts field[4], int32_t* base, size_t stride) {
    auto record = [&](int l) { return reinterpret_cast<__m128i*>(base + size_t(l) * stride); };
#if defined(__AVX512F__)
    for (int l = 0; l < kNativeLanes; ++l)
        _mm_storeu_si128(record(l), _mm_setr_epi32(field[0][l], field[1][l], field[2][l], field[3][l]));
#elif defined(__AVX2__)
    // Per 128-bit half: xy01 holds fields 0 and 1 of records 0 and 1 (4 and 5) interleaved,
    // and r[l] ends as record l in its low half and record l + 4 in its high half.
    const __m256i f0 = __m256i(field[0]), f1 = __m256i(field[1]), f2 = __m256i(field[2]), f3 = __m256i(field[3]);
    const __m256i xy01 = _mm256_unpacklo_epi32(f0, f1), xy23 = _mm256_unpackhi_epi32(f0, f1);
    const __m256i zw01 = _mm256_unpacklo_epi32(f2, f3), zw23 = _mm256_unpackhi_epi32(f2, f3);
    const __m256i r[4] = {_mm256_unpacklo_epi64(xy01, zw01), _mm256_unpackhi_epi64(xy01, zw01),
                          _mm256_unpacklo_epi64(xy23, zw23), _mm256_unpackhi_epi64(xy23, zw23)};
    for (int l = 0; l < 4; ++l) {
        _mm_storeu_si128(record(l), _mm256_castsi256_si128(r[l]));
        _mm_storeu_si128(record(l + 4), _mm256_extracti128_si256(r[l], 1));
    }
#else
    const __m128i f0 = __m128i(field[0]), f1 = __m128i(field[1]), f2 = __m128i(field[2]), f3 = __m128i(field[3]);
    const __m128i xy01 = _mm_unpacklo_epi32(f0, f1), xy23 = _mm_unpackhi_epi32(f0, f1);
    const __m128i zw01 = _mm_unpacklo_epi32(f2, f3), zw23 = _mm_unpackhi_epi32(f2, f3);
    _mm_storeu_si128(record(0), _mm_unpacklo_epi64(xy01, zw01));
    _mm_storeu_si128(record(1), _mm_unpackhi_epi64(xy01, zw01));
    _mm_storeu_si128(record(2), _mm_unpacklo_epi64(xy23, zw23));
    _mm_storeu_si128(record(3), _mm_unpackhi_epi64(xy23, zw23));
#endif
}

}  // namespace senca
