// The step a command is at, for the errors that come without a name (an allocation failure):
// main reports "out of memory while reading head.nrrd". Scoped: a step ends with its block.
#pragma once

#include <exception>
#include <string>
#include <utility>

namespace isohull::cli {

class Step {
public:
    explicit Step(std::string what) : previous_(std::exchange(current(), std::move(what))) {}
    // Left in place when an exception leaves the step, for main to name.
    ~Step() {
        if (std::uncaught_exceptions() == exceptions_) current() = std::move(previous_);
    }
    Step(const Step&) = delete;
    Step& operator=(const Step&) = delete;

    // The innermost step of this thread now; empty outside every step. Per thread: `extract`
    // reads the next INPUT on a thread of its own while it extracts the one before.
    static std::string& current() {
        thread_local std::string step;
        return step;
    }

private:
    std::string previous_;
    int exceptions_ = std::uncaught_exceptions();
};

}  // namespace isohull::cli
