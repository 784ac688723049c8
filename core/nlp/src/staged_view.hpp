// The stage structure of a StagedProblem: its instances placed in stages, evaluated into dense
// stage blocks with the same compiled functions as the flat view (internal to core/nlp).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "belay/nlp/stage_structure.hpp"
#include "belay/nlp/staged.hpp"

namespace belay::nlp {

class StagedView final : public StageStructure {
 public:
  // Places every instance of a finalized `problem` with declared stages; null, with the reason
  // in `why`, if the stages do not partition the variables or an instance fits no stage. Throws
  // std::logic_error if the problem promised explicit dynamics and the pattern says otherwise.
  static std::unique_ptr<StagedView> place(StagedProblem& problem, std::string& why);

  // After the problem moved (StagedProblem's move constructor and assignment).
  void rebind(StagedProblem& problem) { p_ = &problem; }

  int n_stages() const override { return static_cast<int>(stages_.size()); }
  const StageInfo& stage(int k) const override { return stages_.at(static_cast<std::size_t>(k)); }
  Range parameters() const override { return params_; }
  bool explicit_dynamics() const override { return explicit_; }

  bool eval_values(std::span<const double> x, std::vector<StageBlocks>& blocks) override;
  bool eval_jacobians(std::span<const double> x, std::vector<StageBlocks>& blocks) override;
  bool eval_hessians(std::span<const double> x, double sigma, std::span<const double> lambda,
                     std::vector<StageBlocks>& blocks) override;

 private:
  // One instance of the problem, in its stage.
  struct Placed {
    int instance = 0;
    int stage = 0;
    bool dynamics = false;  // its rows are dynamics rows of the stage (else stage rows)
    int row_pos = 0;        // position of its first row in that stage's row list
    std::vector<int> col;   // the v_k column of each local variable
  };

  explicit StagedView(StagedProblem& p) : p_(&p) {}
  void check_sizes(const std::vector<StageBlocks>& blocks) const;
  void check_explicit() const;

  StagedProblem* p_;
  std::vector<StageInfo> stages_;
  // Per stage, the runs of v_k columns that some instance's Hessian entries touch: the Hessian
  // is zeroed and checked only on these runs' blocks (with explicit dynamics the x_{k+1}
  // columns, half of a stage block, are never written).
  std::vector<std::vector<Range>> hess_runs_;
  // f(block) for every block of stage k's Hessian that those runs span.
  template <class F>
  void for_each_hessian_block(int k, std::vector<StageBlocks>& blocks, F&& f) const {
    const auto& runs = hess_runs_[static_cast<std::size_t>(k)];
    Eigen::MatrixXd& H = blocks[static_cast<std::size_t>(k)].hessian;
    for (const Range& a : runs)
      for (const Range& c : runs) f(H.block(a.offset, c.offset, a.size, c.size));
  }
  std::vector<Placed> placed_;
  Range params_;
  bool explicit_ = false;
};

}  // namespace belay::nlp
