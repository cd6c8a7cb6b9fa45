#pragma once
// Each subcommand of `graspbench` lives in its own <name>.cpp beside this header and is added by main.cpp.
// Subcommands throw graspbench::UsageError (exit code 2) for bad input and arguments.

#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

namespace graspbench::cli {

/// Bad arguments or bad input files: the message names the file/key and what was expected; exit 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void addSceneCommand(CLI::App& app);    // scene validate
void addPickCommand(CLI::App& app);     // pick
void addRenderCommand(CLI::App& app);   // render
void addDetectCommand(CLI::App& app);   // detect
void addTrialsCommand(CLI::App& app);   // trials, check
void addDatagenCommand(CLI::App& app);  // datagen
void addTrainCommand(CLI::App& app);    // train
void addEvalCommand(CLI::App& app);     // eval
void addModelCommand(CLI::App& app);    // model create, model info
void addMergeCommand(CLI::App& app);    // merge
void addCompareCommand(CLI::App& app);  // compare

}  // namespace graspbench::cli
