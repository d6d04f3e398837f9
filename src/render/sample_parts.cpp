#include "render/sample_parts.h"

#include <algorithm>
#include <regex>

#include "core/error.h"

namespace senca {

std::optional<std::vector<SampleRange>> parse_sample_ranges(const std::string& text) {
    std::vector<SampleRange> ranges;
    const std::regex one(R"((\d{1,9}):(\d{1,9}))");
    size_t start = 0;
    while (true) {
        const size_t comma = text.find(',', start);
        const std::string piece = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        std::smatch m;
        if (!std::regex_match(piece, m, one)) return std::nullopt;
        SampleRange r{std::stoi(m[1]), std::stoi(m[2])};
        if (r.begin >= r.end) return std::nullopt;
        ranges.push_back(r);
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return ranges;
}

std::string format_sample_ranges(const std::vector<SampleRange>& ranges) {
    std::string s;
    for (const SampleRange& r : ranges) {
        if (!s.empty()) s += ",";
        s += std::to_string(r.begin) + ":" + std::to_string(r.end);
    }
    return s;
}

std::vector<SampleRange> missing_samples(std::vector<SampleRange> held, int spp) {
    std::sort(held.begin(), held.end(), [](const SampleRange& a, const SampleRange& b) { return a.begin < b.begin; });
    std::vector<SampleRange> missing;
    int next = 0;  // the first sample not known to be held
    for (const SampleRange& r : held) {
        if (r.begin > next) missing.push_back({next, std::min(r.begin, spp)});
        next = std::max(next, r.end);
        if (next >= spp) break;
    }
    if (next < spp) missing.push_back({next, spp});
    return missing;
}

SampleRange parse_sample_range_flag(const std::string& text, int spp) {
    const std::regex pattern(R"((\d{1,9}):(\d{1,9}))");
    std::smatch m;
    if (!std::regex_match(text, m, pattern))
        throw InputError("--sample-range: expected A:B (samples A..B-1 of every pixel), e.g. 0:16, got '" + text + "'");
    const SampleRange r{std::stoi(m[1]), std::stoi(m[2])};
    if (r.begin >= r.end || r.end > spp)
        throw InputError("--sample-range: " + text + " is out of range (need 0 <= A < B <= --spp " + std::to_string(spp) +
                         ")");
    return r;
}

SampleRange part_sample_range(int index, int count, int spp) {
    return {int(int64_t(index) * spp / count), int(int64_t(index + 1) * spp / count)};
}

SampleRange parse_part_flag(const std::string& text, int spp) {
    const std::regex pattern(R"((\d{1,9})/(\d{1,9}))");
    std::smatch m;
    if (!std::regex_match(text, m, pattern))
        throw InputError("--part: expected I/K (task I of K, from 0), e.g. 3/8, got '" + text + "'");
    const int index = std::stoi(m[1]), count = std::stoi(m[2]);
    if (count < 1 || index >= count)
        throw InputError("--part: " + text + " is out of range (need 0 <= I < K)");
    if (count > spp)
        throw InputError("--part: " + text + " splits --spp " + std::to_string(spp) + " into more parts than samples");
    return part_sample_range(index, count, spp);
}

ImageMetadata sample_part_metadata(const std::vector<SampleRange>& ranges, int spp, uint32_t seed, int max_depth) {
    ImageMetadata metadata;
    int samples = 0;
    for (const SampleRange& r : ranges) samples += r.count();
    metadata.ints[kSamplesKey] = samples;
    metadata.strings[kSampleRangeKey] = format_sample_ranges(ranges);
    metadata.ints[kSppKey] = spp;
    metadata.ints[kSeedKey] = static_cast<int>(seed);
    metadata.ints[kMaxDepthKey] = max_depth;
    return metadata;
}

Image merge_sample_parts(const std::vector<std::string>& paths, ImageMetadata& metadata) {
    if (paths.empty()) throw InputError("senca merge: no parts given");
    struct Part {
        std::string path;
        Image image;
        int samples = 0, spp = 0, seed = 0, max_depth = 0;
        std::vector<SampleRange> ranges;
    };
    std::vector<Part> parts;
    for (const std::string& path : paths) {
        if (image_format_for(path) != ImageFormat::Exr)
            throw InputError(path, 0, "not a senca sample part (not an .exr file)");
        ImageMetadata header;
        Part part;
        part.path = path;
        part.image = read_image(path, OutputEncoding::Linear, &header);
        const auto int_of = [&](const char* key) {
            auto it = header.ints.find(key);
            if (it == header.ints.end())
                throw InputError(path, 0,
                                 std::string("not a senca sample part (no ") + key +
                                     " attribute; render parts with --sample-range)");
            return it->second;
        };
        part.samples = int_of(kSamplesKey);
        part.spp = int_of(kSppKey);
        part.seed = int_of(kSeedKey);
        part.max_depth = int_of(kMaxDepthKey);
        auto text = header.strings.find(kSampleRangeKey);
        if (text == header.strings.end())
            throw InputError(path, 0, std::string("not a senca sample part (no ") + kSampleRangeKey + " attribute)");
        std::optional<std::vector<SampleRange>> ranges = parse_sample_ranges(text->second);
        int count = 0;
        if (ranges)
            for (const SampleRange& r : *ranges) count += r.end <= part.spp ? r.count() : -(1 << 30);
        if (!ranges || count != part.samples)
            throw InputError(path, 0,
                             std::string("not a senca sample part (") + kSampleRangeKey + " '" + text->second +
                                 "' does not match " + kSamplesKey + " " + std::to_string(part.samples) + " and " +
                                 kSppKey + " " + std::to_string(part.spp) + ")");
        part.ranges = *ranges;
        if (!parts.empty()) {
            const Part& first = parts.front();
            const auto mismatch = [&](const std::string& what, const std::string& mine, const std::string& theirs) {
                throw InputError(path, 0, what + " " + mine + " differs from " + theirs + " in " + first.path);
            };
            if (part.image.width != first.image.width || part.image.height != first.image.height)
                mismatch("size", std::to_string(part.image.width) + "x" + std::to_string(part.image.height),
                         std::to_string(first.image.width) + "x" + std::to_string(first.image.height));
            if (part.spp != first.spp) mismatch("spp", std::to_string(part.spp), std::to_string(first.spp));
            if (part.seed != first.seed)
                mismatch("seed", std::to_string(uint32_t(part.seed)), std::to_string(uint32_t(first.seed)));
            if (part.max_depth != first.max_depth)
                mismatch("max-depth", std::to_string(part.max_depth), std::to_string(first.max_depth));
        }
        parts.push_back(std::move(part));
    }

    // No sample twice: every range against its neighbour in order of their starts.
    struct Owned {
        SampleRange range;
        size_t part;
    };
    std::vector<Owned> all;
    for (size_t i = 0; i < parts.size(); ++i)
        for (const SampleRange& r : parts[i].ranges) all.push_back({r, i});
    std::sort(all.begin(), all.end(), [](const Owned& a, const Owned& b) { return a.range.begin < b.range.begin; });
    for (size_t k = 1; k < all.size(); ++k)
        if (all[k].range.begin < all[k - 1].range.end) {
            const Owned& a = all[k - 1];
            const Owned& b = all[k];
            const Owned& later = a.part > b.part ? a : b;  // name the file listed later
            const Owned& earlier = a.part > b.part ? b : a;
            throw InputError(parts[later.part].path, 0,
                             "samples " + format_sample_ranges({later.range}) + " overlap samples " +
                                 format_sample_ranges({earlier.range}) + " of " + parts[earlier.part].path);
        }

    // The weighted mean in double, the parts in order of their first sample, so any order of
    // the files on the command line gives the same bytes.
    std::sort(parts.begin(), parts.end(),
              [](const Part& a, const Part& b) { return a.ranges.front().begin < b.ranges.front().begin; });
    const Part& first = parts.front();
    const int w = first.image.width, h = first.image.height;
    std::vector<double> sum(size_t(w) * size_t(h) * 3, 0.0);
    long long total = 0;
    for (const Part& part : parts) {
        total += part.samples;
        for (size_t i = 0; i < part.image.pixels.size(); ++i)
            for (int c = 0; c < 3; ++c) sum[3 * i + c] += double(part.image.pixels[i][c]) * part.samples;
    }
    Image merged(w, h);
    for (size_t i = 0; i < merged.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) merged.pixels[i][c] = float(sum[3 * i + c] / double(total));

    // The union of the ranges, adjacent ones joined: "A:B" when contiguous.
    std::vector<SampleRange> joined;
    for (const Owned& o : all) {
        if (!joined.empty() && joined.back().end == o.range.begin)
            joined.back().end = o.range.end;
        else
            joined.push_back(o.range);
    }
    metadata = {};
    metadata.ints[kSamplesKey] = int(total);
    metadata.strings[kSampleRangeKey] = format_sample_ranges(joined);
    metadata.ints[kSppKey] = first.spp;
    metadata.ints[kSeedKey] = first.seed;
    metadata.ints[kMaxDepthKey] = first.max_depth;
    return merged;
}

}  // namespace senca
