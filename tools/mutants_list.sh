# tools/mutants_list.sh — the mutations of tools/mutants.sh (sourced by it; not run alone).
# Each entry: mutation NAME FILE BEFORE AFTER WHAT — the file (several candidates as "a|b": the
# text must occur exactly once over all of them), the exact "before" text, the "after" text,
# and the bug in words. Add one for what you add to core/ (docs/mutation-check.md).
# shellcheck shell=bash

mutation difelice-exponent core/drag/drag_law.cpp \
  'const double chi = 3.7 - 0.65' \
  'const double chi = 2.7 - 0.65' \
  'Di Felice exponent chi = 3.7 - 0.65 exp(..) becomes 2.7 - 0.65 exp(..)'

mutation half-drag-bottom core/fpm/exchange.cpp \
  'cell.kappa = solids > 0.0 ? beta[c] / solids : 0.0;' \
  'cell.kappa = (k == 0 ? 0.5 : 1.0) * (solids > 0.0 ? beta[c] / solids : 0.0);' \
  'the exchange: the drag coefficient kappa of the solids halved in the bottom cell layer (k == 0)'

mutation half-beta-bottom core/fpm/fpm.cpp \
  'beta[c] = fpm_beta(law, fpm, gas, ep, sphere_fraction[c], speed);' \
  'beta[c] = (k == 0 ? 0.5 : 1.0) * fpm_beta(law, fpm, gas, ep, sphere_fraction[c], speed);' \
  'update_beta(): beta_FPM halved in the bottom cell layer (gas momentum source and solids alike)'

mutation torque-sign core/fpm/exchange.cpp \
  $'    load.torque_Nm[0] += r[1] * f[2] - r[2] * f[1];\n    load.torque_Nm[1] += r[2] * f[0] - r[0] * f[2];\n    load.torque_Nm[2] += r[0] * f[1] - r[1] * f[0];' \
  $'    load.torque_Nm[0] -= r[1] * f[2] - r[2] * f[1];\n    load.torque_Nm[1] -= r[2] * f[0] - r[0] * f[2];\n    load.torque_Nm[2] -= r[0] * f[1] - r[1] * f[0];' \
  'sphere_load [Eq. 27] (fixed-sphere and coupled runs alike): fluid torque with the wrong sign'

mutation beta-inside-ignored core/fpm/fpm.cpp \
  'if (sphere_fraction >= 1.0) return fpm.beta_inside;' \
  '/* mutant: beta_inside ignored, alpha_s = 1 gets the mixture beta_FPM */' \
  'fpm_beta(): cells with alpha_s = 1 get the mixture drag law instead of beta_inside'

mutation umf-top-quarter core/step/min_fluidization.hpp \
  'u_max - 0.25 * (u_max - u_min)' \
  'u_max - 0.5 * (u_max - u_min)' \
  'u_mf: the plateau is the median over the top half of the ramp instead of the top quarter'

mutation umf-fixed-bed-threshold core/step/min_fluidization.hpp \
  'fit_fixed_bed(u, dp, n, 0.7 * plateau)' \
  'fit_fixed_bed(u, dp, n, 0.9 * plateau)' \
  'u_mf: fixed-bed branch taken below 0.9 instead of 0.7 of the plateau'

mutation pressure-force-dropped core/step/coupled.cpp \
  'const dem::V3 f_new = drag + dem::V3{sum[3], sum[4], sum[5]};' \
  'const dem::V3 f_new = drag;' \
  'particles [Eq. 25]: the - V_p grad p(x_i) term dropped'

mutation deposit-weights core/fractions/particle_deposit.hpp \
  '{{1.0 - fx, fx}' \
  '{{1.0 - 0.9 * fx, fx}' \
  'cloud-in-cell weights: the lower factor 1 - 0.9 t along x, not 1 - t (they sum to 1 + 0.1 t)'

mutation tangential-not-rotated core/dem/contact_law.hpp \
  'return std::sqrt(r2 > 0.0 ? ratio : 1.0) * r;' \
  'return xi;' \
  'rotate_history(): the tangential spring is not projected/rotated into the current contact plane'

mutation sweep-sd-over-n 'io/series_stats.hpp|app/sweep.cpp' \
  'std::sqrt(var / double(g.size() - 1))' \
  'std::sqrt(var / double(g.size()))' \
  'series.csv: standard deviation over n instead of n - 1'

mutation output-before-forces core/step/coupled.cpp \
  'record_.spheres[s].fluid_force = dem::V3(load.force_N);' \
  'record_.spheres[s].fluid_force = live.external_force;' \
  'the step record (trajectory, spheres .vtp) takes the sphere force before this step'"'"'s forces() overwrote it (the previous step'"'"'s; zero at the first step and for a fixed sphere)'

# bugs this change fixed, planted back
mutation difelice-voidage core/drag/drag_law.cpp \
  'std::pow(void_fraction, 1.0 - chi)' \
  'std::pow(void_fraction, -chi)' \
  'Di Felice in the Re form of Eq. 11 with eps^(-chi) instead of eps^(1 - chi) (1/eps too much drag)'

mutation boundary-half-drag core/fpm/exchange.cpp \
  'count > 0 ? 0.5 * (vel[d][f] + vel[d][f + fs[d]]) : 0.0;' \
  'count > 0 ? ((lo ? vel[d][f] : 0.0) + (hi ? vel[d][f + fs[d]] : 0.0)) / 2.0 : 0.0;' \
  'the exchange: u~ of a boundary cell (inlet layer, wall cells) leaves out the unsolved face, so its solids lose that half of the drag (as before 2026-12-16)'

mutation last-good-one-iterate core/step/coupled.cpp \
  'gas_->restore_time_step();  // the gas as the step began' \
  'gas_->restore_previous_iterate();  // the gas as the step began' \
  'numerical trouble restores only the last outer iteration, not the gas at the step'"'"'s start'

mutation time-term-halved core/gas/simple.cpp \
  'const double m = m_step * cv;' \
  'const double m = 0.5 * m_step * cv;' \
  'gas momentum: the implicit-Euler time term rho eps V / dt halved (steady states unchanged)'

mutation momentum-interior-wall-row core/gas/simple.cpp \
  'j >= 1 && j + 2 <= fd[1]' \
  'j >= 0 && j + 2 <= fd[1]' \
  'gas momentum: the faces of the row at the y = 0 wall formed as interior ones (their wall side read as a neighbour)'

mutation umf-rising-plateau core/step/min_fluidization.hpp \
  'slope * (u_max - top_start) > 0.1 * plateau' \
  'slope * (u_max - top_start) > 10.0 * plateau' \
  'u_mf: a top quarter that still rises is taken as a plateau (a pure Ergun curve gives a u_mf)'

# the step engine (issue 10)
mutation explicit-first-step-lagged core/step/coupled.cpp \
  'const bool first = steps_ == 0 && first_graph_;' \
  'const bool first = false && first_graph_;' \
  'explicit coupling: the first step lagged too (its DEM with the forces of the guessed start field)'

mutation graph-edges-dropped core/step/step_graph.cpp \
  '      tbb::flow::make_edge(*nodes_[std::size_t(it - stages.begin())], *nodes_[n]);' \
  '      (void)it, tbb::flow::make_edge(start_, *nodes_[n]);' \
  'the plan turned into a graph without its edges: every stage starts at once'

mutation frozen-cap-old core/step/simulation.cpp \
  'const double max_fraction = config_.bed.max_particle_fraction;' \
  'const double max_fraction = 1.0 - config_.fpm.eps_fic;' \
  'the frozen bed capped at (1 - eps_fic)(1 - alpha_s) = 0.26 (1 - alpha_s) again, not the packing limit 0.64'

# several spheres and the guard (issues 11, 12)
mutation alpha-uncapped core/step/coupled.cpp \
  'const double alpha = std::min(sphere_fraction_[c], 1.0);' \
  'const double alpha = sphere_fraction_[c];' \
  'coupled fractions: alpha_s = sum of the spheres fractions not capped at 1 where spheres share cells'

mutation guard-void-floor-ignored core/step/coupled_monitor.cpp \
  'if (e >= eps_min && e > 0.0 && e <= 1.0 + 1e-12) continue;  // (NaN fails)' \
  'if (e > 0.0 && e <= 1.0 + 1e-12) continue;  // (NaN fails)' \
  'the guard: a void fraction below guard.min_void_fraction passes (only eps > 0 is checked)'

mutation restore-void-fraction core/step/coupled.cpp \
  'void_fraction_ = std::move(s.void_fraction);' \
  '(void)s.void_fraction;' \
  'restart: the void fraction of the step before (the gas old time level) not restored'

mutation restore-rebuild-reference core/dem/dem_state.cpp \
  'x_ref_ = std::move(s.x_ref);' \
  'x_ref_ = p_.position;' \
  'restart: the neighbour lists rebuild reference positions taken from the restored positions'

mutation checkpoint-checksum-ignored io/checkpoint.cpp \
  '(verify_checksum && fnv1a(b.substr(0, b.size() - 8)) != sum))' \
  '(false && fnv1a(b.substr(0, b.size() - 8)) != sum))' \
  'checkpoint reader: the checksum never compared'

mutation guard-pair-overlap-unchecked core/dem/contact_kernel.hpp \
  'bool too_deep_here = delta > overlap_bound * (Uniform ? ri : std::min(ri, rj));' \
  'bool too_deep_here = false;' \
  'the guard: a particle pair overlapping beyond guard.max_overlap not flagged'

mutation runner-end-time-unchecked core/step/runner.cpp \
  'if (end_time_reached(s.time_s(), rules.end_time_s, s.step_s())) return StopReason::EndTime;' \
  '(void)rules.end_time_s;' \
  'the runner: run.end_time never stops a run'

mutation output-failure-dropped io/output_thread.cpp \
  'if (failure_) std::rethrow_exception(std::exchange(failure_, nullptr));' \
  'failure_ = nullptr;' \
  'the output thread: a failed snapshot write never raised'

mutation bubble-at-level core/fractions/bed_measures.hpp \
  'bubble_cells += void_fraction[c] > bubble_level;' \
  'bubble_cells += void_fraction[c] >= bubble_level;' \
  'bed measures: a cell at ε = 0.8 counted as a bubble'

mutation kernel-owner-runs-short core/dem/contact_kernel.hpp \
  'for (int q = b.n + kOwnerRun; q < nt; q += kOwnerRun) std::fill_n(b.own + q, kOwnerRun, i);' \
  'for (int q = b.n + kOwnerRun; q < nt; q += kOwnerRun) std::fill_n(b.own + q, kOwnerRun, i + 1);' \
  'contact kernel: pass 1 gives an owner'"'"'s pairs past its 16th the next particle as owner'

mutation kernel-gather-owner core/dem/contact_kernel.hpp \
  'const std::uint32_t i = b.own[q], jj = other[b.e[q]];' \
  'const std::uint32_t i = b.own[q > 0 ? q - 1 : 0], jj = other[b.e[q]];' \
  'contact kernel: the gather takes each pair'"'"'s owner from the pair before it'

mutation kernel-open-carry-lost core/dem/contact_kernel.hpp \
  'open = Open{fi, ti_sum};' \
  'open = Open{};' \
  'contact kernel: the sums of an owner whose pairs span two batches not carried to the next'

mutation kernel-stream-clears-springs core/dem/contact_kernel.hpp \
  'for (; hist_streamed + 16 <= entries_end; hist_streamed += 16) {' \
  'for (; hist_streamed + 16 <= entries_end; hist_streamed += 16, histories[hist_streamed] = F3{}) {' \
  'contact kernel: the stream prefetch (a hint) made to change the springs it passes'

mutation kernel-tail-dropped core/dem/contact_kernel.hpp \
  'tail<Uniform>(i, b.tail0[o], b.tail1[o], sums, acc);' \
  '(void)acc;' \
  'contact kernel: the wall and sphere entries of each owner skipped'

mutation kernel-spring-never-cleared core/dem/contact_kernel.hpp \
  'if (was > t) histories[e] = F3{};' \
  '(void)was;' \
  'contact kernel: a particle pair that separates keeps its tangential spring'

mutation tail-wall-gamma-of-pairs core/dem/contact_kernel.hpp \
  'const double gamma = Uniform ? gamma_wall[wl] : law.contact_damping(1.0 / imi);' \
  'const double gamma = Uniform ? gamma_pp : law.contact_damping(1.0 / imi);' \
  'contact kernel, one particle kind: the walls damped as a pair of particles is'

mutation gather-gamma-owner-mass core/dem/contact_kernel.hpp \
  'b.gamma[q] = inv_m == 0.0 ? 0.0 : lw.contact_damping(1.0 / inv_m);' \
  'b.gamma[q] = inv_m == 0.0 ? 0.0 : lw.contact_damping(1.0 / imi);' \
  'contact kernel, several sizes or species: a pair damped with the owner'"'"'s mass, not m_eff'

mutation fused-rows-first-writer core/dem/dem_solver.cpp \
  'phase_of(blk) > phase_of(best)' \
  'phase_of(blk) < phase_of(best)' \
  'DEM blocks: a cell row integrated by the block that writes it first, not last'

mutation fused-rows-kept-across-rebuild core/dem/dem_solver.cpp \
  '  need_rebuild_ = false;
  last_writer_stale_ = true;' \
  '  need_rebuild_ = false;' \
  'DEM blocks: the rows'"'"' last writers kept from the neighbour list before the rebuild'

mutation blocks-rows-split-half-skipped core/dem/dem_solver.cpp \
  'for (int half = 0; half < 2; ++half)' \
  'for (int half = 0; half < 1; ++half)' \
  'DEM blocks, a wide shallow bed on 2 threads: the phases'"'"' blocks of the upper rows never run'

mutation wall-spring-never-rotated core/dem/contact_kernel.hpp \
  'const V3 xi_rot = dot(h, n) == 0.0 ? h : rotate_history(h, n, 1.0);' \
  'const V3 xi_rot = h;' \
  'contact kernel: a wall spring with a normal part (a placed one) kept unrotated'

mutation block-graph-kept-across-rebuild core/dem/dem_solver.cpp \
  '  last_writer_stale_ = true;
  block_graph_stale_ = true;' \
  '  last_writer_stale_ = true;' \
  'DEM blocks: the graph of the non-empty blocks kept from the neighbour list before the rebuild'

mutation block-graph-claims-unready core/dem/block_lanes.hpp \
  'left[q].load(std::memory_order_acquire) != 0)' \
  'false)' \
  'DEM block graph: a lane takes a block before the blocks it must follow are done'

mutation block-graph-diagonal-edges-dropped core/dem/block_graph.hpp \
  'if (kb < 0 || kb >= layers || mb < 0 || mb >= strips) continue;' \
  'if (kb < 0 || kb >= layers || mb < 0 || mb >= strips || (dk != 0 && dm != 0)) continue;' \
  'DEM block graph: no edge between blocks a layer and a strip apart'

mutation block-graph-z-wrap-ignored core/dem/block_graph.hpp \
  'if (wrap_z) kb = (kb + layers) % layers;' \
  '' \
  'DEM block graph: no edge between the top and the bottom layer where z wraps'

mutation springs-stale-after-restore core/dem/dem_state.cpp \
  '  list_ = std::move(s.list);
  spring_set_stale_ = true;' \
  '  list_ = std::move(s.list);' \
  'DEM restore: the kernel'"'"'s per-entry spring flags kept from the list before the restart'

mutation springs-stale-after-placing core/dem/dem_state.cpp \
  '  spring_set_stale_ = true;
  return placed;' \
  '  return placed;' \
  'placed springs (a bed file'"'"'s): the kernel'"'"'s spring flags kept from the pass before the last placing'

mutation plane-grain-halved core/grid/plane_loop.hpp \
  'return int(2 * std::max<std::size_t>(planes, 1));' \
  'return int(std::max<std::size_t>(planes, 1));' \
  'the gas loops'"'"' grain: pieces of half the minimum cells (the shortest piece too short)'

mutation search-uniform-cut core/dem/contact_search.cpp \
  'cut_u = 2.0 * ri + skin_,' \
  'cut_u = 2.0 * ri + 0.9 * skin_,' \
  'contact search: the one cut-off of a bed of one size without a tenth of the skin'

mutation pressure-from-zero-kept-guess core/gas/pressure_solver.cpp \
  'if (from_zero) for_cells(n, [&](std::size_t m) { x[m] = 0.0; });' \
  '' \
  'pressure solve from zero: the guess not zeroed (the residual b belongs to x = 0)'

mutation vcycle-from-zero-undivided core/gas/pressure_solver.cpp \
  'x[c] = b[c] * inv_diag[c];' \
  'x[c] = b[c];' \
  'multigrid: the first half sweep from zero without the division by the diagonal'

mutation vcycle-prolongation-wrong-colour core/gas/pressure_solver.cpp \
  'for (int i = (j + k) & 1; i < g.n[0]; i += 2)' \
  'for (int i = 1 - ((j + k) & 1); i < g.n[0]; i += 2)' \
  'multigrid: the coarse correction added to colour 1 (which the next half sweep overwrites)'

mutation rebuild-bytes-walls-too core/dem/contact_search.cpp \
  'while (pe > o0 && !is_particle(list.other[pe - 1])) --pe;' \
  ';' \
  'rebuild: the kernel'"'"'s spring bytes trusted for wall and sphere entries too (their springs lost)'

mutation search-run-without-x-plus-1 core/dem/contact_search.cpp \
  'runs[0] = Run{cell_start_[c], cell_start_[c + 2]};' \
  'runs[0] = Run{cell_start_[c], cell_start_[c + 1]};' \
  'rebuild: an interior cell'"'"'s first run without its x + 1 neighbour cell (those pairs never listed)'

mutation search-runs-rows-swapped core/dem/contact_search.cpp \
  'const std::size_t row[4] = {c + nx, c - nx + nxy, c + nxy, c + nx + nxy};' \
  'const std::size_t row[4] = {c + nx, c + nxy, c - nx + nxy, c + nx + nxy};' \
  'rebuild: two forward rows of an interior cell swapped (the same pairs in another order: another sum order)'

mutation pack-cache-scene-skin io/scene_bed.cpp \
  'pack_params.skin_m = pack_cache_skin() * cs.dem.particle_diameter_m;' \
  '(void)pack_cache_skin;' \
  'pack cache: a bed packed at the scene'"'"'s skin under the name of the default skin'

# (AVX-512F and VL builds only: elsewhere the vector test is not compiled and this survives)
mutation search-avx512-tail-mask-short core/dem/contact_search.cpp \
  'left == 8 ? 0xFFFFFFu : (1u << (3 * left)) - 1u' \
  'left == 8 ? 0xFFFFFFu : (1u << (2 * left)) - 1u' \
  'rebuild: the vector candidate test'"'"'s last group loads 2 of 3 coordinates a candidate (pairs lost)'

mutation tail-uniform-wrong-radius core/dem/contact_kernel.hpp \
  'const double ri = rad[Uniform ? 0 : i], imi = im[Uniform ? 0 : i];' \
  'const double ri = 0.5 * rad[Uniform ? 0 : i], imi = im[Uniform ? 0 : i];' \
  'contact kernel: the tail (walls, spheres) of a uniform bed with half the radius'

mutation deposit-bucket-chunk-order core/fractions/particle_deposit.hpp \
  'work.order[fill[plane[i]]++] = std::uint32_t(i);' \
  'work.order[fill[plane[i]]++] = std::uint32_t(i + (ch > 0 && i == ch * kChunk));' \
  'deposit: the plane sort'"'"'s first particle of every chunk but the first replaced by the next'

mutation cic-chunk-shifted core/fractions/particle_deposit.hpp \
  'return position(order[m0 + std::uint32_t(q)]);' \
  'return position(order[m0 + std::uint32_t(q > 0 ? q - 1 : 0)]);' \
  'deposit: each particle of a chunk but its first scattered with the stencil of the one before'

mutation cic-chunk-outlet-kept core/fractions/particle_deposit.hpp \
  'return above[q] ? CicStencil{} : cg.corners(base[q], f[0][q], f[1][q], f[2][q]);' \
  'return cg.corners(base[q], f[0][q], f[1][q], f[2][q]);' \
  'stencils found by chunks: a point above the outlet keeps the top layer'"'"'s cells'

mutation particle-forces-chunk-stale core/step/coupled.cpp \
  'if (k == 0)' \
  'if (q == r.begin())' \
  'particle forces: only the first chunk of stencils of a range found (the later ones reuse it)'

mutation rebuild-bytes-unmarked core/dem/contact_search.cpp \
  'marks = spring_set->data();' \
  'marks = nullptr;' \
  'rebuild: the new list'"'"'s spring bytes all 0 (a carried spring that opens is never cleared)'

mutation integration-avx512-gravity-rotation core/dem/integration.cpp \
  'G1 = _mm512_setr_pd(g.z, g.x, g.y, g.z, g.x, g.y, g.z, g.x),' \
  'G1 = _mm512_setr_pd(g.y, g.z, g.x, g.y, g.z, g.x, g.y, g.z),' \
  'integration: the vector loop'"'"'s gravity in lanes 8-15 (z of particle 2 to x of particle 5) one component off (z-gravity on x)'

mutation integration-avx512-last-group-displacement core/dem/integration.cpp \
  'ACC = _mm512_mask_max_pd(ACC, __mmask8((1u << left) - 1u), d2, ACC);' \
  'ACC = _mm512_mask_max_pd(ACC, __mmask8(((1u << left) - 1u) >> 1), d2, ACC);' \
  'integration: the skin test ignores the last particle of each group of eight (a move unseen)'

mutation integration-avx512-max-lets-nan core/dem/integration.cpp \
  'ACC = _mm512_mask_max_pd(ACC, __mmask8((1u << left) - 1u), d2, ACC);' \
  'ACC = _mm512_mask_max_pd(ACC, __mmask8((1u << left) - 1u), ACC, d2);' \
  'integration: the skin test'"'"'s max with its operands swapped (a NaN displacement replaces the largest)'

mutation integration-avx512-max-unmasked core/dem/integration.cpp \
  'ACC = _mm512_mask_max_pd(ACC, __mmask8((1u << left) - 1u), d2, ACC);' \
  'ACC = _mm512_max_pd(d2, ACC);' \
  'integration: the skin test counts the zero-filled lanes past a range'"'"'s end (they fall under gravity)'

mutation avx512-xyz-split-z-lane core/dem/avx512_xyz.hpp \
  'iz_c = _mm512_setr_epi64(0, 1, 2, 3, 4, 9, 12, 15);' \
  'iz_c = _mm512_setr_epi64(0, 1, 2, 3, 4, 9, 12, 14);' \
  'the x, y, z split of eight V3: the last one'"'"'s z taken from its y (candidate test, skin test)'

mutation sphere-cells-last-x-dropped core/fractions/sphere_fraction.cpp \
  'for (int a = 0; a < n; ++a) xv[a] =' \
  'for (int a = 0; a + 1 < n; ++a) xv[a] =' \
  'sphere subdivision: the last sub-cell centre along x never set (its padding: never inside)'

mutation sphere-cells-count-kept core/fractions/sphere_fraction.cpp \
  'std::fill(count.begin(), count.end(), 0);' \
  '(void)0;' \
  'sphere subdivision: the per-x counts not reset between cut cells'

mutation rebuild-right-moves-ascending core/dem/contact_search.cpp \
  'for (std::size_t b = blocks; b-- > 0;)' \
  'for (std::size_t b = 0; b < blocks; ++b)' \
  'rebuild: the regions moving right moved in ascending order (one overwrites the next before it moves)'

mutation rebuild-spill-at-region-place core/dem/contact_search.cpp \
  'std::copy(spill.begin(), spill.end(), entries + place(b) + block_in_region_[b]);' \
  'std::copy(spill.begin(), spill.end(), entries + place(b));' \
  'rebuild: a block'"'"'s spilled entries copied over its region'"'"'s instead of behind them'

mutation rebuild-spill-not-kept-up core/dem/contact_search.cpp \
  'spilling = spilling || n + k > room;' \
  'spilling = n + k > room;' \
  'rebuild: after a block spills, a later particle that fits goes back into its region (out of order)'

mutation exchange-share-one core/fpm/exchange.cpp \
  'cell.particle_share = particle_share ? (*particle_share)[c] : 0.0;' \
  'cell.particle_share = particle_share ? 1.0 : 0.0;' \
  'the exchange: every cell'"'"'s particle share r_c read as 1 (the particles take the drag of cells they share with a sphere, or clipped)'

mutation permute-scalars-crossed core/dem/bodies.cpp \
  'radius[i] = v.x, inv_mass[i] = v.y, inv_inertia[i] = v.z;' \
  'radius[i] = v.x, inv_mass[i] = v.z, inv_inertia[i] = v.y;' \
  'rebuild'"'"'s sort: each particle'"'"'s inverse mass and inverse inertia swapped'

mutation gas-gain-one-direction core/step/coupled.cpp \
  's[d] += beta_[c] * V * (solid_.u[d][c] - cell_exchange_.gas_velocity(d, c));' \
  's[0] += beta_[c] * V * (solid_.u[d][c] - cell_exchange_.gas_velocity(d, c));' \
  'the exchange stage: what the gas gains over whole cells summed into x for every direction (the one-pass sum of 043ebed)'

mutation correction-position-full-step core/dem/dem_solver.hpp \
  'return {span, 0.5 * span * span};' \
  'return {span, span * span};' \
  'corrected explicit coupling: the position correction ΔF Δt_gas²/m instead of half of it (held_acceleration_response)'

mutation correction-sphere-dropped core/step/coupled.cpp \
  'if (corrects_lag() && !live.fixed) {' \
  'if (false && corrects_lag() && !live.fixed) {' \
  'corrected explicit coupling: the free spheres keep the plain lag (only the particles corrected)'

mutation correction-snapshot-index core/step/coupled.cpp \
  'const dem::V3 a = (f_new - ps.external_force[i]) * ps.inv_mass[i];' \
  'const dem::V3 a = (f_new - ps.external_force[q]) * ps.inv_mass[i];' \
  'corrected explicit coupling: the held force read at the snapshot'"'"'s index, not where the particle is now'
