// A path-traced frame split by its samples: parts rendered with --sample-range, each an EXR
// whose header says which samples of every pixel it holds, and their merge, the
// sample-count-weighted mean (trace/trace_settings.h says why that is the whole render).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/image_file.h"

namespace senca {

// A half-open range of sample indices [begin, end).
struct SampleRange {
    int begin = 0, end = 0;
    int count() const { return end - begin; }
};

// The header attributes of a sample part (an EXR from --sample-range or `senca merge`).
inline constexpr const char* kSamplesKey = "senca.samples";          // int: how many samples each pixel holds
inline constexpr const char* kSampleRangeKey = "senca.sampleRange";  // string: "A:B", or "A:B,C:D" if not contiguous
inline constexpr const char* kSppKey = "senca.spp";                  // int: the samples per pixel of the whole render
inline constexpr const char* kSeedKey = "senca.seed";                // int: the seed (its 32 bits)
inline constexpr const char* kMaxDepthKey = "senca.maxDepth";        // int: the most bounces

// "A:B[,C:D...]", each 0 <= begin < end; nullopt if malformed.
std::optional<std::vector<SampleRange>> parse_sample_ranges(const std::string& text);
std::string format_sample_ranges(const std::vector<SampleRange>& ranges);

// The samples of 0..spp-1 that none of `held` covers, in order, adjacent ones joined.
std::vector<SampleRange> missing_samples(std::vector<SampleRange> held, int spp);

// --sample-range A:B for a render of `spp` samples per pixel: 0 <= A < B <= spp, else InputError.
SampleRange parse_sample_range_flag(const std::string& text, int spp);

// Task I's share of a render split into K parts: samples [floor(I spp / K), floor((I + 1) spp / K)),
// so the K parts cover 0..spp-1 once, their sizes within one sample of each other.
SampleRange part_sample_range(int index, int count, int spp);
// --part I/K (0 <= I < K <= spp), else InputError.
SampleRange parse_part_flag(const std::string& text, int spp);

// The header of a part holding `ranges` of a render of spp samples per pixel.
ImageMetadata sample_part_metadata(const std::vector<SampleRange>& ranges, int spp, uint32_t seed, int max_depth);

// The merge of the parts in these files: the same size, spp, seed and max depth, no sample
// twice (else InputError naming the file); the mean in double, the parts in order of their first
// sample, so any order of the files gives the same bytes. `metadata` gets the merged header.
Image merge_sample_parts(const std::vector<std::string>& paths, ImageMetadata& metadata);

}  // namespace senca
