#include "slam/vocab/keyframe_database.h"

#include <algorithm>
#include <map>
#include <thread>

#include <gtest/gtest.h>

namespace slam {
namespace {

// Root plus `words` leaves: word w is node w + 1. The database only needs
// the word count and the scoring.
Vocabulary flatVocabulary(int words) {
    VocabularyData v;
    v.branching = words;
    v.depth = 1;
    v.parents.push_back(VocabularyData::kNoParent);
    v.weights.push_back(0.0);
    for (int w = 0; w < words; ++w) {
        v.parents.push_back(0);
        v.weights.push_back(1.0);
    }
    v.descriptors.assign(v.parents.size() * 32, 0);
    for (int w = 0; w < words; ++w)
        v.descriptors[static_cast<std::size_t>(w + 1) * 32] = static_cast<std::uint8_t>(w);
    auto voc = Vocabulary::create(std::move(v), "flat");
    EXPECT_TRUE(voc.ok());
    return std::move(voc).value();
}

BowVector uniform(std::initializer_list<WordId> words) {
    std::vector<BowEntry> e;
    for (WordId w : words) e.push_back({w, 1.0});
    return BowVector::fromContributions(e);
}

std::vector<int> ids(const std::vector<PlaceCandidate>& c) {
    std::vector<int> out;
    for (const auto& x : c) out.push_back(x.id);
    return out;
}

class KeyframeDatabaseTest : public ::testing::Test {
protected:
    KeyframeDatabaseTest() : vocabulary_(flatVocabulary(20)), db_(vocabulary_) {}
    void SetUp() override {
        ASSERT_TRUE(db_.add(1, uniform({0, 1, 2, 3})).ok());
        ASSERT_TRUE(db_.add(2, uniform({0, 1, 2, 4})).ok());
        ASSERT_TRUE(db_.add(3, uniform({10, 11, 12, 13})).ok());
        ASSERT_TRUE(db_.add(4, uniform({0, 1, 2, 3})).ok());
        ASSERT_TRUE(db_.add(5, uniform({0, 5, 6, 7})).ok());
    }
    Vocabulary vocabulary_;
    KeyframeDatabase db_;
    const BowVector query_ = uniform({0, 1, 2, 3});
};

TEST_F(KeyframeDatabaseTest, RelocalisationKeepsBestSharersSortedWithTiesById) {
    const auto c = db_.relocalisationCandidates(query_, {}, {});
    // 1 and 4 share 4 words; 2 shares 3 < 0.8 * 4; 5 shares 1; 3 none.
    ASSERT_EQ(ids(c), (std::vector<int>{1, 4}));
    EXPECT_DOUBLE_EQ(c[0].score, 1.0);
    EXPECT_DOUBLE_EQ(c[0].groupScore, 1.0);
    EXPECT_EQ(c[0].sharedWords, 4);
}

TEST_F(KeyframeDatabaseTest, LoopCandidatesHonourExclusionsAndMinScore) {
    EXPECT_EQ(ids(db_.loopCandidates(query_, {1}, {}, {})), (std::vector<int>{4}));
    const auto c = db_.loopCandidates(query_, {1, 4}, {}, {});
    ASSERT_EQ(ids(c), (std::vector<int>{2}));
    EXPECT_DOUBLE_EQ(c[0].score, 0.75);
    PlaceQueryParams strict;
    strict.minScore = 0.8;
    EXPECT_TRUE(db_.loopCandidates(query_, {1, 4}, {}, strict).empty());
    EXPECT_TRUE(db_.loopCandidates(uniform({19}), {}, {}, {}).empty());
}

TEST_F(KeyframeDatabaseTest, ScoresAccumulateOverCovisibilityGroups) {
    PlaceQueryParams all;
    all.minSharedWordsRatio = 0.0;
    all.minGroupScoreRatio = 0.0;
    // No grouping: sorted by score, ties by id.
    auto c = db_.relocalisationCandidates(query_, {}, all);
    ASSERT_EQ(ids(c), (std::vector<int>{1, 4, 2, 5}));
    EXPECT_DOUBLE_EQ(c[3].score, 0.25);

    // 2 and 5 are covisible: their group scores 0.75 + 0.25 = 1.0 and is
    // represented once, by 2 (the better); 1 and 4 stand alone.
    const CovisiblesFn covisibles = [](int id) -> std::vector<int> {
        if (id == 2) return {5, 3};
        if (id == 5) return {2, 2};
        return {};
    };
    c = db_.relocalisationCandidates(query_, covisibles, all);
    ASSERT_EQ(ids(c), (std::vector<int>{1, 4, 2}));
    EXPECT_DOUBLE_EQ(c[2].groupScore, 1.0);
    EXPECT_DOUBLE_EQ(c[2].score, 0.75);

    // Excluded keyframes neither appear nor add to a group.
    c = db_.loopCandidates(query_, {2, 4}, covisibles, all);
    ASSERT_EQ(ids(c), (std::vector<int>{1, 5}));
    EXPECT_DOUBLE_EQ(c[1].groupScore, 0.25);

    // The group-score cut: only groups within 75 % of the best survive.
    PlaceQueryParams cut = all;
    cut.minGroupScoreRatio = 0.75;
    EXPECT_EQ(ids(db_.loopCandidates(query_, {2, 4}, covisibles, cut)), (std::vector<int>{1}));
}

TEST_F(KeyframeDatabaseTest, EraseRemovesFromTheIndex) {
    EXPECT_TRUE(db_.erase(1));
    EXPECT_FALSE(db_.erase(1));
    EXPECT_FALSE(db_.contains(1));
    EXPECT_EQ(db_.size(), 4u);
    EXPECT_EQ(ids(db_.relocalisationCandidates(query_, {}, {})), (std::vector<int>{4}));
    ASSERT_TRUE(db_.add(1, uniform({10, 11})).ok());  // an id may come back
    EXPECT_EQ(ids(db_.relocalisationCandidates(uniform({10, 11, 12, 13}), {}, {})),
              (std::vector<int>{3}));
    db_.clear();
    EXPECT_EQ(db_.size(), 0u);
    EXPECT_TRUE(db_.relocalisationCandidates(query_, {}, {}).empty());
}

TEST_F(KeyframeDatabaseTest, AddRejectsDuplicatesAndForeignWords) {
    auto s = db_.add(1, uniform({0}));
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.error().message.find("keyframe 1 is already indexed"), std::string::npos);
    s = db_.add(9, uniform({0, 25}));
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.error().message.find("word 25"), std::string::npos) << s.error().message;
    EXPECT_FALSE(db_.contains(9));
}

TEST_F(KeyframeDatabaseTest, CovisibilityCallbackMayUseTheDatabase) {
    PlaceQueryParams all;
    all.minSharedWordsRatio = 0.0;
    const CovisiblesFn covisibles = [this](int id) {
        std::vector<int> out;
        for (int other = 1; other <= 5; ++other)
            if (other != id && db_.contains(other))
                out.push_back(other);  // would deadlock under the lock
        return out;
    };
    EXPECT_FALSE(db_.relocalisationCandidates(query_, covisibles, all).empty());
}

TEST(KeyframeDatabase, ConcurrentAddsEraseAndQueries) {
    const Vocabulary vocabulary = flatVocabulary(64);
    KeyframeDatabase db(vocabulary);
    auto bowOf = [](int id) {
        return uniform({static_cast<WordId>(id % 64), static_cast<WordId>((id * 7) % 64),
                        static_cast<WordId>((id * 13) % 64)});
    };
    std::atomic<bool> failed{false};
    auto writer = [&](int first) {
        for (int id = first; id < first + 300; ++id) {
            if (!db.add(id, bowOf(id)).ok()) failed = true;
            if (id % 3 == 0 && !db.erase(id)) failed = true;
        }
    };
    auto reader = [&] {
        PlaceQueryParams all;
        all.minSharedWordsRatio = 0.0;
        all.minGroupScoreRatio = 0.0;
        for (int q = 0; q < 200; ++q) {
            const auto c = db.relocalisationCandidates(bowOf(q), {}, all);
            for (std::size_t i = 1; i < c.size(); ++i)
                if (c[i - 1].groupScore < c[i].groupScore ||
                    (c[i - 1].groupScore == c[i].groupScore && c[i - 1].score == c[i].score &&
                     c[i - 1].id > c[i].id))
                    failed = true;
        }
    };
    std::thread a(writer, 0), b(writer, 1000), r(reader);
    a.join();
    b.join();
    r.join();
    EXPECT_FALSE(failed);
    EXPECT_EQ(db.size(), 400u);  // 600 added, every third erased

    // Same database, same query: the same answer.
    PlaceQueryParams all;
    all.minSharedWordsRatio = 0.0;
    EXPECT_EQ(ids(db.relocalisationCandidates(bowOf(5), {}, all)),
              ids(db.relocalisationCandidates(bowOf(5), {}, all)));
}

}  // namespace
}  // namespace slam
