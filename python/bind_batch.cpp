// Batch evaluation from Python (docs/python.md, "Many states at once"): rows
// of the numpy arrays are states; the work runs on C++ threads with the GIL
// released.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "modyn/algorithms/batch.hpp"

namespace modyn::python {

namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct PyBatch {
  PyBatch(const Model& m, int threads) : stamp(m), batch(m, threads) {}
  ModelStamp stamp;
  BatchEvaluator batch;
  BatchEvaluator& checked() {
    stamp.check(*stamp.model, "BatchEvaluator");
    return batch;
  }
};

// N x n rows (states) as the evaluator's n x N columns; the size checked
// here so that the message speaks of rows.
MatrixX columns(const RowMatrix& rows, Eigen::Index n, Eigen::Index cols, const char* what) {
  if (rows.rows() != n || rows.cols() != cols)
    throw ArgumentError(std::string("BatchEvaluator: ") + what + " must be " + std::to_string(n) +
                        " x " + std::to_string(cols) + " (one row per state), got " +
                        std::to_string(rows.rows()) + " x " + std::to_string(rows.cols()));
  return rows.transpose();
}

}  // namespace

void bindBatch(py::module_& m) {
  py::class_<PyBatch>(m, "BatchEvaluator",
                      "Many states at once on several threads (one Data each, the model shared); "
                      "rows are states; the same results whatever the thread count")
      .def(py::init<const Model&, int>(), py::arg("model"), py::arg("threads") = 0,
           py::keep_alive<1, 2>())
      .def_property_readonly("threads", [](const PyBatch& b) { return b.batch.threads(); })
      .def(
          "rnea",
          [](PyBatch& b, const RowMatrix& Q, const RowMatrix& V, const RowMatrix& A) {
            BatchEvaluator& e = b.checked();
            const Model& mo = e.model();
            const MatrixX q = columns(Q, Q.rows(), mo.nq, "Q"),
                          v = columns(V, Q.rows(), mo.nv, "V"),
                          a = columns(A, Q.rows(), mo.nv, "A");
            MatrixX tau;
            {
              const py::gil_scoped_release release;
              e.rnea(q, v, a, tau);
            }
            return RowMatrix(tau.transpose());
          },
          py::arg("Q"), py::arg("V"), py::arg("A"), "N x nv torques for N x nq, N x nv, N x nv")
      .def(
          "aba",
          [](PyBatch& b, const RowMatrix& Q, const RowMatrix& V, const RowMatrix& TAU) {
            BatchEvaluator& e = b.checked();
            const Model& mo = e.model();
            const MatrixX q = columns(Q, Q.rows(), mo.nq, "Q"),
                          v = columns(V, Q.rows(), mo.nv, "V"),
                          tau = columns(TAU, Q.rows(), mo.nv, "TAU");
            MatrixX qdd;
            {
              const py::gil_scoped_release release;
              e.aba(q, v, tau, qdd);
            }
            return RowMatrix(qdd.transpose());
          },
          py::arg("Q"), py::arg("V"), py::arg("TAU"), "N x nv accelerations")
      .def(
          "crba",
          [](PyBatch& b, const RowMatrix& Q) {
            BatchEvaluator& e = b.checked();
            const MatrixX q = columns(Q, Q.rows(), e.model().nq, "Q");
            std::vector<MatrixX> M;
            {
              const py::gil_scoped_release release;
              e.crba(q, M);
            }
            return M;
          },
          py::arg("Q"), "a list of N nv x nv inertia matrices")
      .def(
          "frame_placements",
          [](PyBatch& b, const RowMatrix& Q, const std::string& frame) {
            BatchEvaluator& e = b.checked();
            const MatrixX q = columns(Q, Q.rows(), e.model().nq, "Q");
            const int f = b.stamp.model->frameId(frame);
            std::vector<Transform> T;
            {
              const py::gil_scoped_release release;
              e.framePlacements(q, f, T);
            }
            std::vector<Matrix4> out;
            out.reserve(T.size());
            for (const Transform& t : T) out.push_back(t.matrix());
            return out;
          },
          py::arg("Q"), py::arg("frame"), "a list of N 4x4 world_T_frame");
}

}  // namespace modyn::python
