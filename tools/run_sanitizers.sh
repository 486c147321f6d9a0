#!/usr/bin/env bash
# The sanitizer runs of the test suite (part of the README's test command and of CI):
# - build-asan/: AddressSanitizer + UndefinedBehaviorSanitizer (a UBSan report aborts the
#   test: -fno-sanitize-recover=undefined), the whole GoogleTest suite except the benchmark
#   harness's peers (Ceres, IPOPT are not built there);
# - build-tsan/: ThreadSanitizer, the tests that run code in parallel (the batch runner's,
#   the LOSL map's and the same-problem keys' jobs on lib/thread_pool.h, and the pool's own test).
# Each prints ctest's own closing line with its test count.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${SAILTRAJ_JOBS:-2}
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}

echo "== ASan+UBSan: the test suite (build-asan/; $SECONDS s into the sanitizer runs)"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Asan -DSAILTRAJ_BUILD_TESTS=ON \
  -DSAILTRAJ_BUILD_BENCH=OFF -DSAILTRAJ_BUILD_PYTHON=OFF -DSAILTRAJ_INSTALL=OFF >/dev/null
cmake --build build-asan -j"$jobs"
# The full designs (a complete transfer, spacecraft 2, the perigee-stage CLI designs, the
# pole-sitter optima and north-south transfers: 10-30 s each in Release, 4-10 min under ASan+UBSan) are left out; the same library code is
# reached by the cheaper pipeline tests (a failing guess, the caller's stop, a starved
# spacecraft-2 solve) and the CLI tests. README.md lists them.
# Five LOSL-map tests that only check other properties of the same 16-sample map (20-60 s each
# under the sanitizers: each test process computes the map again) are left out too; the map's
# code runs under ASan through StopsAreWhereTheySay, CsvLayout, the thread-count test, the
# paper-figures test and the CLI test.
# Likewise the SSO tests that check properties of the same orbit (each process generates it
# again: 10-20 s each under the sanitizers); the SSO's construction runs under ASan through
# ConstructionConvergesAsThePaperDescribes (both Sun phases), the LOSL-map features test and
# the CLI's sso tests. The inverse method's brute-force grid check (70 s there; the method runs
# under ASan through its other tests). And the dense backend on the larger transcription (Eigen's dense QR,
# 19 s there; the sparse backends run the same test). The same-problem grid of 160 initial
# guesses (40 s there; it runs under ThreadSanitizer below) and the batch CLI's repeat test
# (100 s; its library code runs under ASan through SameProblem.SharedDesigns...).
# CMake's regular expressions allow at most 9 parenthesised groups: add names as plain
# alternatives, not new groups (with 11 groups ctest excluded nothing).
slow='^(TransferPipeline\.(OneGuessReachesTheHeo|RateStageTightens|AltitudeBackOffLifts|LengtheningsCarry)|Spacecraft2\.(PairWithTheSameHeo|SecantPredictorPair)|CliMission\.(TheDefaultMissionFileGives|ThePaperMissionFileDesigns)|CliDesignBlock\.|GuessTask\.TheRecordNamesItsVerifiedFiles|SameProblem\.(ARepeatRecords|RepeatsOfThePaperGrid)|CliBatch\.|PoleSitterOptimizer\.NearlyFlatTable2Row|PoleSitterDesign\.ReachesTable2Row|CliPoleSitter\.SolvesTheFlatRow|DgeoTransfer\.(SeventyFiveKilometresOfTable41|SeasonalNorthToSouthIsNearlyFree)|DgeoHybridTransfer\.Fig410NoPropellantAtBeta004|CliDgeo\.TransferWritesAVerifiedOptimum|CliDgeo\.HybridTransferFileVerifiesAndATamperedCopyFails|CliOptimize\.TheDefaultGivesACertified|CliOptimize\.AStopAtTheMeshLimit|PoleSitterTransfer\.ShortTransferOfSection741|CliPoleSitterTransfer\.ShortTransferWritesAVerifiedFile|InverseMethod\.SailAttitudeMatchesABruteForceGridSearch|LoslMap\.(A250KmStop|MirrorSymmetry|CutoffsAreTheFlyby|DailyDistances|SummaryAndEnums)|.*SsoPhaseTest\.(EveryTabulatedState|DisplacedSouth|MonodromyIsSymplectic)|Sso\.(IdenticalFromRunToRun|MinimumMoonDistance|TheTwoSunPhasesGiveDistinctOrbits)|.*BackendTest\.AllBackendsAgreeOnLargerTranscriptionShape/dense)'
ctest --test-dir build-asan -j"$jobs" --output-on-failure --timeout 1500 -E "$slow"

echo "== ThreadSanitizer: the tests that run in parallel (build-tsan/; $SECONDS s into the sanitizer runs)"
tsan_tests=(thread_pool_test batch_runner_test losl_map_test same_problem_test)
cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=Tsan -DSAILTRAJ_BUILD_TESTS=ON \
  -DSAILTRAJ_BUILD_BENCH=OFF -DSAILTRAJ_BUILD_PYTHON=OFF -DSAILTRAJ_INSTALL=OFF >/dev/null
cmake --build build-tsan -j"$jobs" --target "${tsan_tests[@]}"
# Only the subset is built, without the CLI (its --jobs runs the same library pools); its
# tests are selected by their executable's label (the others are placeholders
# "<name>_NOT_BUILT"), and the CLI's case (LoslMapCli) is left out.
# Of the same-problem tests, the grid's keys on 2 threads and the designs handed between
# threads (not the 5 s design of two guesses).
# Of the LOSL map's tests, those that run its pool differently (2 workers, 1 against 3) and
# the paper-figures map; the others check other properties of the same
# 2-worker map.
ctest --test-dir build-tsan -j"$jobs" --output-on-failure --timeout 1500 \
  -L "^($(IFS='|'; echo "${tsan_tests[*]}"))\$" \
  -E '^(LoslMap\.(A250KmStop|MirrorSymmetry|CutoffsAreTheFlyby|DailyDistances|SummaryAndEnums|CsvLayout)|LoslMapCli\.|SameProblem\.ARepeatRecords)'

echo "== sanitizer runs done ($SECONDS s)"
