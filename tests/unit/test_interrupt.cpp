// The interrupt guard: SIGINT and SIGTERM only set the engine's flag (and the renderer's poll throws
// rt::Interrupted), the first signal restores the default action so a second one kills, a signal the
// process ignores stays ignored, and the destructor puts the old handlers back.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include "app/interrupt.h"

namespace rt {
namespace {

void (*currentHandler(int signalNumber))(int) {
    struct sigaction current {};
    sigaction(signalNumber, nullptr, &current);
    return current.sa_handler;
}

// Each test starts from the default dispositions, whatever this process inherited (a test run from a
// background job has SIGINT ignored, which the guard would rightly keep), and leaves them as it found them.
class Interrupt : public ::testing::Test {
protected:
    void SetUp() override {
        struct sigaction defaultAction {};
        defaultAction.sa_handler = SIG_DFL;
        sigemptyset(&defaultAction.sa_mask);
        sigaction(SIGINT, &defaultAction, &inheritedInt_);
        sigaction(SIGTERM, &defaultAction, &inheritedTerm_);
    }
    void TearDown() override {
        interruptFlag().store(false);  // no later test in this binary starts with a stop requested
        sigaction(SIGINT, &inheritedInt_, nullptr);
        sigaction(SIGTERM, &inheritedTerm_, nullptr);
    }

private:
    struct sigaction inheritedInt_ {};
    struct sigaction inheritedTerm_ {};
};

TEST_F(Interrupt, SigintSetsTheFlagAndThePollThrows) {
    InterruptGuard guard;
    EXPECT_FALSE(interruptRequested());
    EXPECT_NO_THROW(throwIfInterrupted());
    ASSERT_EQ(std::raise(SIGINT), 0);  // the process lives on: the handler only set the flag
    EXPECT_TRUE(interruptRequested());
    EXPECT_EQ(InterruptGuard::signalReceived(), SIGINT);
    EXPECT_THROW(throwIfInterrupted(), Interrupted);
    // After the first signal both are back to the default, so a second Ctrl-C ends the process at once.
    EXPECT_EQ(currentHandler(SIGINT), SIG_DFL);
    EXPECT_EQ(currentHandler(SIGTERM), SIG_DFL);
}

TEST_F(Interrupt, SigtermToo) {
    InterruptGuard guard;
    ASSERT_EQ(std::raise(SIGTERM), 0);
    EXPECT_TRUE(interruptRequested());
    EXPECT_EQ(InterruptGuard::signalReceived(), SIGTERM);
}

TEST_F(Interrupt, ANewGuardStartsClearAndTheOldHandlerComesBack) {
    void (*before)(int) = currentHandler(SIGINT);
    {
        InterruptGuard guard;
        EXPECT_FALSE(interruptRequested());
        EXPECT_EQ(InterruptGuard::signalReceived(), 0);
        EXPECT_NE(currentHandler(SIGINT), before);
        EXPECT_NE(currentHandler(SIGTERM), SIG_DFL);
    }
    EXPECT_EQ(currentHandler(SIGINT), before);
}

TEST_F(Interrupt, AnIgnoredSignalStaysIgnored) {
    struct sigaction ignore {}, previous {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    sigaction(SIGINT, &ignore, &previous);
    {
        InterruptGuard guard;
        EXPECT_EQ(currentHandler(SIGINT), SIG_IGN);
        ASSERT_EQ(std::raise(SIGINT), 0);
        EXPECT_FALSE(interruptRequested());
    }
    EXPECT_EQ(currentHandler(SIGINT), SIG_IGN);
    sigaction(SIGINT, &previous, nullptr);
}

TEST_F(Interrupt, ASecondSignalKillsTheProcess) {
    // In a child, so the default action ends the child and not the test.
    pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        InterruptGuard guard;
        std::raise(SIGINT);
        if (!interruptRequested()) ::_exit(1);
        std::raise(SIGINT);
        ::_exit(2);  // not reached when the second signal took the default action
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status)) << "exit status " << WEXITSTATUS(status);
    EXPECT_EQ(WTERMSIG(status), SIGINT);
}

}  // namespace
}  // namespace rt
