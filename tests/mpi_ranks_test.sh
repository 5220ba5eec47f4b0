#!/usr/bin/env bash
# The FE parts under mpirun (README.md "Running on several MPI ranks"): the same
# input on 1 and on 2 ranks must give the same numbers.
#  (a) apps/hondros_fe_2d.prm (FE only, static; 1 rank UMFPACK, 2 ranks PETSc CG +
#      GAMG to ||b - K u||/||b|| <= 1e-10): every stress of profiles.csv within
#      1e-7 sigma0, so the Hondros errors (in units of sigma0) agree to 1e-7.
#  (b) apps/brazilian_fe_platens_2d.prm at D = 12.5 mm and 8x the platen speed
#      (DEM replicated, FE platens distributed): the first 1500 steps within 1e-8
#      of the largest load, the peak load of the run to failure within 2 % (see
#      the comments below).
#  (c) rank 0 alone writes the DEM output, every rank its FE piece (.pvtu + .pvd).
#  (d) a scene without an FE part is refused on 2 ranks (exit 1, with the reason).
#  (e) a run with FE platens stopped and resumed on 2 ranks gives the results of (b)'s first
#      1500 steps exactly; its checkpoint is refused on 1 rank.
# usage: mpi_ranks_test.sh CARNEIRO SOURCE_DIR WORKDIR MPIEXEC
set -uo pipefail
carneiro=$1 src=$2 work=$3 mpiexec=$4
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
run() { # run NAME NP ARGS...
  local name=$1 np=$2; shift 2
  if [ "$np" -eq 1 ]; then "$carneiro" "$@" --threads 1 --output "$work/$name" > "$work/$name.log" 2>&1
  else "$mpiexec" -n "$np" "$carneiro" "$@" --threads 1 --output "$work/$name" > "$work/$name.log" 2>&1; fi
  local rc=$?
  [ $rc -eq 0 ] || { cat "$work/$name.log"; fail "$name exited with $rc"; }
}
json() { # json FILE KEY: the value (fails on a missing key, null, NaN or inf)
  python3 "$src/tests/json_value.py" "$1" "$2" || kill -TERM $$
}

# (a) Hondros, FE only
hondros=(--set "Output/Plots=false")
run hondros_np1 1 "$src/apps/hondros_fe_2d.prm" "${hondros[@]}"
run hondros_np2 2 "$src/apps/hondros_fe_2d.prm" "${hondros[@]}"
s0=$(json "$work/hondros_np1/summary.json" sigma0_Pa)
[ "$(json "$work/hondros_np1/summary.json" n_fe_dofs)" = "$(json "$work/hondros_np2/summary.json" n_fe_dofs)" ] ||
  fail "Hondros: different numbers of DoFs"
paste -d, "$work/hondros_np1/profiles.csv" "$work/hondros_np2/profiles.csv" | awk -F, -v s0="$s0" '
  NR == 1 { n = NF / 2 }  # columns per file
  NR > 1 { for (c = 5; c <= 6; ++c) { d = $c - $(c + n); if (d < 0) d = -d; if (d > m) m = d } ; rows++ }
  END { printf "Hondros: %d points, max |sigma(2 ranks) - sigma(1 rank)| / sigma0 = %.3g\n", rows, m / s0;
        exit !(rows == 42 && m / s0 < 1e-7) }' || fail "Hondros stresses differ between 1 and 2 ranks"
for key in max_error_loaded_diameter max_error_horizontal_diameter; do
  a=$(json "$work/hondros_np1/summary.json" $key) b=$(json "$work/hondros_np2/summary.json" $key)
  awk -v a="$a" -v b="$b" -v k=$key 'BEGIN { d = a - b; if (d < 0) d = -d; printf "  %s: %s and %s\n", k, a, b;
    exit !(d < 1e-7 && a < 0.01) }' || fail "Hondros $key differs: $a, $b"
done

# (b) Brazilian test with FE platens, a small disk; VTU frames for (c)
# (frictionless platens: stick-slip decisions at the contacts would amplify the
# round-off of the rank sums faster than the seating does)
platens=(--set "Disk/Diameter=0.0125" --set "Platens/Speed=0.05" --set "Output/Plots=false"
         --set "Output/Quiet=true" --set "Platens/Friction coefficient=0")
# The runs differ only by the order of the sums over the ranks (K u, tractions:
# last bits) and of the facet loop. The dynamics of the particles seating on the
# platens amplifies such differences by about 10x per 200 steps (measured: equal
# to 10 digits up to step 1600, 1e-4 by step 3000), so the first 1500 steps must
# agree to 1e-8 of their largest load ...
short=("${platens[@]}" --set "Loading/Maximum steps=1500" --set "Output/Statistics interval=20"
       --set "Output/VTU interval=0")
run short_np1 1 "$src/apps/brazilian_fe_platens_2d.prm" "${short[@]}"
run short_np2 2 "$src/apps/brazilian_fe_platens_2d.prm" "${short[@]}"
paste -d, "$work/short_np1/statistics.csv" "$work/short_np2/statistics.csv" | awk -F, '
  NR == 1 { n = NF / 2 }  # columns per file
  NR > 1 { d = $8 - $(8 + n); if (d < 0) d = -d; if (d > m) m = d; if ($8 > top) top = $8; rows++ }
  END { printf "FE platens: %d rows of the first 1500 steps, max |load difference| / max load = %.3g\n", rows,
               m / top; exit !(rows >= 70 && top > 0 && m / top < 1e-8) }' ||
  fail "FE platens: the first steps differ between 1 and 2 ranks"
# ... and a run to failure must give the same peak load within 2 %: a change of
# the platen speed by 1e-12 (relative) moves the peak of this run by 0.15 %
# (3574.6, 3578.4, 3573.2 N; 2 ranks: 3565.7 N), so 2 % is ten times the
# round-off sensitivity while a coupling error (a force counted twice or lost on
# one rank) changes the load by its whole share.
full=("${platens[@]}" --set "Output/VTU interval=10000")
run platens_np1 1 "$src/apps/brazilian_fe_platens_2d.prm" "${full[@]}"
run platens_np2 2 "$src/apps/brazilian_fe_platens_2d.prm" "${full[@]}"
for key in n_particles n_bonds n_fe_dofs time_step_s; do
  [ "$(json "$work/platens_np1/summary.json" $key)" = "$(json "$work/platens_np2/summary.json" $key)" ] ||
    fail "FE platens: $key differs between 1 and 2 ranks"
done
[ "$(json "$work/platens_np2/summary.json" failed)" = true ] || fail "FE platens: the disk did not fail on 2 ranks"
a=$(json "$work/platens_np1/summary.json" peak_load_N) b=$(json "$work/platens_np2/summary.json" peak_load_N)
awk -v a="$a" -v b="$b" 'BEGIN { d = (a - b) / a; if (d < 0) d = -d; printf "  peak load %s N and %s N (%.3g)\n", a, b, d;
  exit !(d < 0.02) }' || fail "FE platens: peak loads $a and $b differ by more than 2 %"
e=$(json "$work/platens_np2/summary.json" energy_balance_error)
awk -v e="$e" 'BEGIN { printf "  energy balance error on 2 ranks %s\n", e; exit !(e < 0.02) }' ||
  fail "FE platens: energy balance error $e on 2 ranks"

# (c) files: DEM output by rank 0, a .pvtu with one piece per rank, the .pvd
for f in summary.json statistics.csv events.csv results.h5 particles.pvd platen_top.pvd platen_bottom.pvd \
         vtu/platen_top_0000.pvtu vtu/platen_top_0000.0.vtu vtu/platen_top_0000.1.vtu; do
  [ -f "$work/platens_np2/$f" ] || fail "missing $f of the 2-rank run"
done
[ "$(grep -c "<Piece" "$work/platens_np2/vtu/platen_top_0000.pvtu")" -eq 2 ] || fail "the .pvtu does not list 2 pieces"

# (e) checkpoints on 2 ranks: the first 1500 steps of (b) stopped at step 700 (the step limit writes a
# checkpoint) and resumed on 2 ranks give the same statistics, events, summary and FE .pvd as the
# uninterrupted run; a resume on 1 rank is refused (the DoF numbering depends on the number of ranks)
run cut_np2 2 "$src/apps/brazilian_fe_platens_2d.prm" "${short[@]}" --set "Loading/Maximum steps=700"
"$mpiexec" -n 2 "$carneiro" --resume "$work/cut_np2" --threads 1 --set "Loading/Maximum steps=1500" \
  > "$work/resume_np2.log" 2>&1 || { cat "$work/resume_np2.log"; fail "the resume on 2 ranks failed"; }
for f in statistics.csv events.csv platen_top.pvd platen_bottom.pvd; do
  cmp -s "$work/short_np2/$f" "$work/cut_np2/$f" || fail "resumed on 2 ranks: $f differs from the uninterrupted run"
done
python3 "$src/tests/json_value.py" --same "$work/short_np2/summary.json" "$work/cut_np2/summary.json" \
  --ignore resumed_from_step || fail "resumed on 2 ranks: summary.json differs from the uninterrupted run"
[ "$(json "$work/cut_np2/summary.json" resumed_from_step)" = 700 ] ||
  fail "the resumed run does not say it continued from step 700 (resumed_from_step)"
echo "FE platens: interrupted at step 700 and resumed on 2 ranks: identical results"
cp -r "$work/cut_np2" "$work/cut_np1"
"$carneiro" --resume "$work/cut_np1" --threads 1 > "$work/resume_np1.log" 2>&1
[ $? -eq 1 ] || { cat "$work/resume_np1.log"; fail "a 2-rank checkpoint resumed on 1 rank was not refused"; }
grep -q "MPI rank" "$work/resume_np1.log" || { cat "$work/resume_np1.log"; fail "no reason given for the refusal"; }

# (d) refusal of a scene without an FE part
"$mpiexec" -n 2 "$carneiro" "$src/apps/brazilian_2d.prm" --threads 1 --output "$work/rigid" > "$work/rigid.log" 2>&1
rc=$?
[ $rc -ne 0 ] || fail "rigid platens on 2 ranks were not refused"
grep -q "runs on one MPI rank" "$work/rigid.log" || { cat "$work/rigid.log"; fail "no reason given for the refusal"; }
echo ok
