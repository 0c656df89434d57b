#pragma once
// Shared pieces of the `modyn` command-line tool: its error type, model loading
// with warnings on stderr, and file reading.
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "modyn/io/load.hpp"

namespace modyn::cli {

// Bad command-line input (unreadable file, malformed states file, ...). main()
// prints the message on stderr and exits with status 1, like modyn::Error.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ModelOptions {
  std::string path;
  bool strict_inertia = false;
  bool floating_base = false;
};

// Whether the file is a modular assembly (.yaml/.yml with an 'aim' key);
// throws InputError when it is and options ask for --floating-base or
// --strict-inertia, which only apply to model files.
bool isAssemblyModel(const ModelOptions& options);

// Load a .urdf/.yaml/.yml model, or generate the model of a modular assembly
// file (a .yaml/.yml with an 'aim' key, its catalogue from its 'catalog' key);
// throws InputError when the file cannot be read, modyn::Error when it is not
// a valid model. Model warnings go to stderr.
std::unique_ptr<Manipulator> loadForCli(const ModelOptions& options);

// Whole content of a file; throws InputError naming `what` and the path.
std::string readFile(const std::string& path, const std::string& what);

// Rows of cells printed as left-aligned columns, indented by two spaces.
void printTable(const std::vector<std::vector<std::string>>& rows, std::ostream& out);
// A number for a table or a message: 6 significant digits.
std::string num(double x);
// `size` comma-separated finite numbers (a --q0, --v0 or --q option, model
// order); throws InputError naming `what`.
VectorX parseNumberList(const std::string& text, int size, const std::string& what);

}  // namespace modyn::cli
