#include "feature/quadtree.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace slam {
namespace {

struct Node {
    float x0, y0, x1, y1;
    std::vector<int> members;  // indices into corners, ascending

    // Corners sit on integer pixels, so a node under half a pixel on both
    // sides holds one position; refusing to split it guarantees termination
    // even for duplicated corners.
    bool splittable() const { return members.size() > 1 && (x1 - x0 > 0.5f || y1 - y0 > 0.5f); }
};

// Children in a fixed order (top-left, top-right, bottom-left, bottom-right),
// empty ones dropped.
std::vector<Node> split(const Node& n, const std::vector<cv::KeyPoint>& corners) {
    const float mx = 0.5f * (n.x0 + n.x1), my = 0.5f * (n.y0 + n.y1);
    Node child[4] = {{n.x0, n.y0, mx, my, {}},
                     {mx, n.y0, n.x1, my, {}},
                     {n.x0, my, mx, n.y1, {}},
                     {mx, my, n.x1, n.y1, {}}};
    for (int i : n.members) {
        const cv::Point2f& p = corners[static_cast<size_t>(i)].pt;
        const int q = (p.x < mx ? 0 : 1) + (p.y < my ? 0 : 2);
        child[q].members.push_back(i);
    }
    std::vector<Node> out;
    for (Node& c : child)
        if (!c.members.empty()) out.push_back(std::move(c));
    return out;
}

std::vector<Node> rootNodes(const std::vector<cv::KeyPoint>& corners, const cv::Rect2f& region) {
    // Square-ish roots: a wide image starts with several side by side.
    const int count = std::max(1, static_cast<int>(std::lround(region.width / region.height)));
    const float w = region.width / static_cast<float>(count);
    std::vector<Node> roots;
    for (int i = 0; i < count; ++i) {
        const float x0 = region.x + w * static_cast<float>(i);
        const float x1 = i + 1 == count ? region.x + region.width : x0 + w;
        roots.push_back({x0, region.y, x1, region.y + region.height, {}});
    }
    for (size_t i = 0; i < corners.size(); ++i) {
        const int r = static_cast<int>((corners[i].pt.x - region.x) / w);
        roots[static_cast<size_t>(std::clamp(r, 0, count - 1))].members.push_back(
            static_cast<int>(i));
    }
    std::erase_if(roots, [](const Node& n) { return n.members.empty(); });
    return roots;
}

// Splits nodes until there are at least `target` of them or none can split.
// While a full round fits in the budget every splittable node splits; after
// that the most populated nodes split first, one by one, so that the final
// nodes follow the density of corners (ties: earlier node first).
std::vector<Node> subdivide(std::vector<Node> nodes, const std::vector<cv::KeyPoint>& corners,
                            size_t target) {
    while (nodes.size() < target) {
        std::vector<size_t> candidates;
        for (size_t i = 0; i < nodes.size(); ++i)
            if (nodes[i].splittable()) candidates.push_back(i);
        if (candidates.empty()) break;

        const bool fullRound = nodes.size() + 3 * candidates.size() <= target;
        if (!fullRound) {
            std::stable_sort(candidates.begin(), candidates.end(), [&](size_t a, size_t b) {
                return nodes[a].members.size() > nodes[b].members.size();
            });
        }
        std::vector<std::vector<Node>> children(nodes.size());
        size_t count = nodes.size();
        for (size_t i : candidates) {
            children[i] = split(nodes[i], corners);
            count += children[i].size() - 1;
            if (!fullRound && count >= target) break;
        }
        std::vector<Node> next;
        next.reserve(count);
        for (size_t i = 0; i < nodes.size(); ++i) {
            if (children[i].empty()) {
                next.push_back(std::move(nodes[i]));
            } else {
                for (Node& c : children[i]) next.push_back(std::move(c));
            }
        }
        nodes = std::move(next);
    }
    return nodes;
}

}  // namespace

std::vector<int> distributeQuadtree(const std::vector<cv::KeyPoint>& corners,
                                    const cv::Rect2f& region, int target) {
    std::vector<int> kept;
    if (target <= 0 || corners.empty() || region.width <= 0 || region.height <= 0) return kept;

    const std::vector<Node> nodes =
        subdivide(rootNodes(corners, region), corners, static_cast<size_t>(target));
    kept.reserve(nodes.size());
    for (const Node& n : nodes) {
        int best = n.members.front();
        for (int i : n.members)
            if (corners[static_cast<size_t>(i)].response >
                corners[static_cast<size_t>(best)].response)
                best = i;
        kept.push_back(best);
    }
    if (kept.size() > static_cast<size_t>(target)) {
        std::stable_sort(kept.begin(), kept.end(), [&](int a, int b) {
            const float ra = corners[static_cast<size_t>(a)].response;
            const float rb = corners[static_cast<size_t>(b)].response;
            return ra > rb || (ra == rb && a < b);
        });
        kept.resize(static_cast<size_t>(target));
    }
    std::sort(kept.begin(), kept.end());
    return kept;
}

}  // namespace slam
