#pragma once
// argv for a parser under test: "prog" followed by the given arguments.

#include <initializer_list>
#include <string>
#include <vector>

namespace slam::test {

class Argv {
public:
    Argv(const char* prog, std::initializer_list<const char*> args) : storage_{prog} {
        for (const char* a : args) storage_.emplace_back(a);
        for (auto& s : storage_) pointers_.push_back(s.data());
    }
    int argc() const { return static_cast<int>(pointers_.size()); }
    char** argv() { return pointers_.data(); }

private:
    std::vector<std::string> storage_;
    std::vector<char*> pointers_;
};

}  // namespace slam::test
