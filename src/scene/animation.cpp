#include "scene/animation.h"

#include <algorithm>
#include <cstdio>

namespace senca {

// Between keys k and k+1 the cubic Hermite segment through p_k and p_k+1 with the Catmull-Rom
// tangents m_k = (p_k+1 - p_k-1) / (t_k+1 - t_k-1) (one-sided at the first and last keys),
// for keys at any spacing (E. Catmull and R. Rom, "A class of local interpolating splines",
// 1974; the Hermite form as in Kochanek and Bartels 1984 with tension, bias and continuity 0):
//   p(s) = h00(s) p_k + h10(s) h m_k + h01(s) p_k+1 + h11(s) h m_k+1,  h = t_k+1 - t_k,
//   h00 = 2s^3 - 3s^2 + 1, h10 = s^3 - 2s^2 + s, h01 = -2s^3 + 3s^2, h11 = s^3 - s^2.
std::vector<double> evaluate_track(const AnimationTrack& track, double frame) {
    const std::vector<double>& at = track.at;
    const size_t n = at.size();
    if (frame <= at.front()) return track.values.front();
    if (frame >= at.back()) return track.values.back();
    const size_t k = size_t(std::upper_bound(at.begin(), at.end(), frame) - at.begin()) - 1;  // at[k] <= frame < at[k+1]
    const std::vector<double>& p0 = track.values[k];
    const std::vector<double>& p1 = track.values[k + 1];
    const double h = at[k + 1] - at[k], s = (frame - at[k]) / h;
    std::vector<double> v(p0.size());
    switch (track.interpolation) {
        case KeyInterpolation::Step: return p0;
        case KeyInterpolation::Linear:
            for (size_t c = 0; c < v.size(); ++c) v[c] = p0[c] + (p1[c] - p0[c]) * s;
            return v;
        case KeyInterpolation::CatmullRom: {
            const size_t before = k > 0 ? k - 1 : k, after = k + 2 < n ? k + 2 : k + 1;
            const double s2 = s * s, s3 = s2 * s;
            const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
            for (size_t c = 0; c < v.size(); ++c) {
                const double m0 = (p1[c] - track.values[before][c]) / (at[k + 1] - at[before]);
                const double m1 = (track.values[after][c] - p0[c]) / (at[after] - at[k]);
                v[c] = h00 * p0[c] + h10 * h * m0 + h01 * p1[c] + h11 * h * m1;
            }
            return v;
        }
    }
    return p0;
}

std::string describe_animation(const Animation& a) {
    char line[512];
    std::snprintf(line, sizeof line, "animation:  frames %d..%d (%d at %g fps, %g s)\n", a.start, a.end, a.frame_count(),
                  a.fps, a.frame_count() / a.fps);
    std::string text = line;
    for (const AnimationTrack& t : a.tracks) {
        std::snprintf(line, sizeof line, "  %-28s %zu key%s at frames %g..%g, %s\n", t.target.c_str(), t.at.size(),
                      t.at.size() == 1 ? "" : "s", t.at.front(), t.at.back(), interpolation_name(t.interpolation));
        text += line;
    }
    for (const ModelAnimation& m : a.models) {
        std::snprintf(line, sizeof line, "  %-28s '%s': %zu channel%s, %g s\n", ("model " + m.model).c_str(), m.name.c_str(),
                      m.channels, m.channels == 1 ? "" : "s", m.duration);
        text += line;
    }
    if (a.orbit) {
        std::snprintf(line, sizeof line, "  %-28s %g turn%s about [%g, %g, %g] through [%g, %g, %g]\n", "camera orbit",
                      a.orbit->turns, a.orbit->turns == 1 ? "" : "s", a.orbit->axis.x, a.orbit->axis.y,
                      a.orbit->axis.z, a.orbit->center.x, a.orbit->center.y, a.orbit->center.z);
        text += line;
    }
    return text;
}

const char* interpolation_name(KeyInterpolation interpolation) {
    switch (interpolation) {
        case KeyInterpolation::Step: return "step";
        case KeyInterpolation::Linear: return "linear";
        case KeyInterpolation::CatmullRom: return "catmull-rom";
    }
    return "?";
}

}  // namespace senca
