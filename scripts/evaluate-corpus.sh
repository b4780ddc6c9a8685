#!/usr/bin/env bash
# The denoising accuracy table of issues #5/#6 on a noisy corpus written by
# scripts/make-noisy-corpus.sh:
#
#   scripts/evaluate-corpus.sh MODEL_DIR NOISY_ROOT OUT_DIR [MDVAE_BINARY] [MODES]
#
# For each protocol (joints-gaussian, estimator): the Gaussian smoother's width is tuned on
# NOISY_ROOT/<protocol>/val (lowest mean MPJPE), then the noisy input, the tuned smoother and
# every denoise mode in MODES (default "regression"; e.g. "regression optimize"; MODE:N sets the
# iteration budget of optimize or finetune-clip, e.g. "optimize:10 optimize:100") are scored on
# NOISY_ROOT/<protocol>/test. Reports: OUT_DIR/<protocol>/<row>.{csv,md}, and
# OUT_DIR/summary.md, one line per protocol and method (means over the test files).
# Extra denoise flags: $DENOISE_FLAGS (e.g. "--opt_iterations 20"); $TEST_LIMIT > 0 keeps
# only the first N test files (optimisation is slow on 2 cores); $PROTOCOLS (default
# "joints-gaussian estimator") picks the protocols. $DECODER_VARIANCES (e.g.
# "4 9 16 36 64"): sigma_x^2 of Eq. 11 is tuned on val like the smoother's width (lowest
# regression MPJPE of the fused joints) and used for every mode on test; unset: the model's.
# $FUSION_GRID (e.g. "0:0 3:3 4:3 3:2:1.5"): pairs OBS:DEC of --fusion_observation_sigma_frames and
# --fusion_decoder_sigma_frames, triples OBS:DEC:SHARP with --fusion_decoder_sharp_speed_m_s, or
# OBS:DEC:SHARP:LIGHT with --fusion_decoder_sharp_sigma_frames LIGHT as well (temporal fusion,
# docs/denoising.md), tuned on val jointly with
# $DECODER_VARIANCES the same way; unset: the model's. $TUNE_ACCEL_LIMIT: "smoother" (the tuned
# smoother's val accel err) or a number (m/s^2): that tuning keeps the lowest MPJPE among the
# settings whose val accel err is at most the limit (scripts/pick_tuned_setting.py); unset: the
# lowest MPJPE alone.
set -euo pipefail
model=${1:?usage: evaluate-corpus.sh MODEL_DIR NOISY_ROOT OUT_DIR [MDVAE] [MODES]}
noisy=${2:?usage}
out=${3:?usage}
mdvae=${4:-./build/mdvae}
modes=${5:-regression}
sigmas=${SMOOTH_SIGMAS:-"1 1.5 2 3 4 6"}
limit=${TEST_LIMIT:-0}
variances=${DECODER_VARIANCES:-}
fast=${FAST_FRACTION:-0.1}
fast_flag=""
if [[ "$fast" != 0 ]]; then fast_flag="--eval_fast_fraction $fast"; fi
fast_label=$(awk -v f="$fast" 'BEGIN { printf "fastest %g%% windows", f * 100 }')
sources=${SOURCES:-"bandai=^dataset- cmu=^[0-9]"}
mkdir -p "$out"

# mean_of CSV COLUMN: the column of the "fused joints" mean row (the smoother's output and
# the denoiser's fused joints: what the smoother's width and the fusion settings are tuned on).
mean_of() {
  awk -F, -v col="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == col) c = i; next }
    $1 == "mean" && $2 == "fused joints" { print $c; exit }' "$1.csv"
}
row_of() {  # CSV LABEL: mpjpe v2v accel_err skate of that mean row
  awk -F, -v label="$2" 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "mpjpe_mm") m = i; if ($i == "v2v_mm") v = i;
      if ($i == "accel_err_m_s2") a = i; if ($i == "skate_m_s") k = i }; next }
    $1 == "mean" && $2 == label { printf "%.1f | %s | %.2f | %s", $m, ($v == "" || $v == "nan" ? "n/a" : sprintf("%.1f", $v)), $a,
      ($k == "" || $k == "nan" ? "n/a" : sprintf("%.3f", $k)); exit }' "$1.csv"
}

# add_observed_row CSV PROTOCOL METHOD LABEL: the row of LABEL restricted to the entries the
# noisy input observed, when the input had missing ones (evaluate adds it then).
add_observed_row() {
  local r
  r=$(row_of "$1" "$4 (observed entries)")
  if [[ -n "$r" ]]; then echo "| $2 | $3, observed entries only | $r |" >> "$summary.tmp"; fi
}

# fast_row CSV LABEL: "GT Accel | Accel | ratio | MPJPE" of LABEL's mean row over the fastest windows.
fast_row() {
  awk -F, -v label="$2 ($fast_label)" -v gt="ground truth ($fast_label)" '
    NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "accel_m_s2") a = i; if ($i == "mpjpe_mm") m = i }; next }
    $1 == "mean" && $2 == gt { g = $a } $1 == "mean" && $2 == label { p = $a; e = $m }
    END { if (g != "" && p != "") printf "%.2f | %.2f | %.2f | %.1f", g, p, p / g, e }' "$1.csv"
}
# source_row CSV LABEL REGEX: mean MPJPE and accel err of LABEL over the files matching REGEX
# (whole-file rows only: not the means, not the windows "file@start").
source_row() {
  awk -F, -v label="$2" -v re="$3" '
    NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "mpjpe_mm") m = i; if ($i == "accel_err_m_s2") a = i }; next }
    $1 != "mean" && $1 !~ /@/ && $2 == label && $1 ~ re && $m != "" { n++; sm += $m; sa += $a }
    END { if (n) printf "%.1f | %.2f | %d", sm / n, sa / n, n }' "$1.csv"
}
# add_breakdowns CSV PROTOCOL METHOD LABEL: the fastest-window and per-source rows of LABEL.
add_breakdowns() {
  local r
  r=$(fast_row "$1" "$4")
  if [[ -n "$r" ]]; then echo "| $2 | $3 | $r |" >> "$fast_summary.tmp"; fi
  for src in $sources; do
    r=$(source_row "$1" "$4" "${src#*=}")
    if [[ -n "$r" ]]; then echo "| $2 | ${src%%=*} | $3 | $r |" >> "$source_summary.tmp"; fi
  done
}

summary="$out/summary.md"
fast_summary="$out/fast.md"
source_summary="$out/sources.md"
{
  echo ""
  echo "On the $fast_label (by ground-truth joint speed) of the test split: HuMoR's Accel (mean acceleration magnitude, m/s^2)"
  echo ""
  echo "| protocol | method | ground truth Accel | method Accel | ratio | MPJPE (mm) |"
  echo "|---|---|---|---|---|---|"
} > "$fast_summary.tmp"
{
  echo ""
  echo "By source (means over the test files of each)"
  echo ""
  echo "| protocol | source | method | MPJPE (mm) | accel err (m/s^2) | files |"
  echo "|---|---|---|---|---|---|"
} > "$source_summary.tmp"
{
  echo "| protocol | method | MPJPE (mm) | V2V (mm) | accel err (m/s^2) | skate (m/s) |"
  echo "|---|---|---|---|---|---|"
} > "$summary.tmp"
for p in ${PROTOCOLS:-joints-gaussian estimator}; do
  dir="$out/$p"
  mkdir -p "$dir"
  test_in="$noisy/$p/test"
  if (( limit > 0 )); then
    test_in="$dir/test_subset"
    mkdir -p "$test_in"
    for f in $(ls "$noisy/$p/test"/*.npz | head -n "$limit"); do ln -sf "$(realpath "$f")" "$test_in/"; done
  fi
  best_sigma="" best=""
  for s in $sigmas; do
    rm -rf "$dir/val_smooth_$s"
    "$mdvae" smooth "$noisy/$p/val" -o "$dir/val_smooth_$s" --smooth_sigma_frames "$s" > /dev/null
    "$mdvae" evaluate --gt "$noisy/$p/val" --pred "$dir/val_smooth_$s" -o "$dir/val_smooth_$s" > /dev/null
    m=$(mean_of "$dir/val_smooth_$s" mpjpe_mm)
    echo "evaluate-corpus: $p smoother sigma $s frames: val MPJPE $m mm"
    if [[ -z "$best" ]] || awk -v a="$m" -v b="$best" 'BEGIN { exit !(a < b) }'; then best=$m; best_sigma=$s; fi
  done
  rm -rf "$dir/smoother"
  "$mdvae" smooth "$test_in" -o "$dir/smoother" --smooth_sigma_frames "$best_sigma" > /dev/null
  # shellcheck disable=SC2086
  "$mdvae" evaluate --gt "$test_in" --pred "$dir/smoother" -o "$dir/smoother" $fast_flag > /dev/null
  echo "| $p | noisy input | $(row_of "$dir/smoother" "noisy input") |" >> "$summary.tmp"
  add_breakdowns "$dir/smoother" "$p" "noisy input" "noisy input"
  add_breakdowns "$dir/smoother" "$p" "Gaussian smoother (sigma $best_sigma)" "fused joints"
  echo "| $p | Gaussian smoother (sigma $best_sigma frames, tuned on val) | $(row_of "$dir/smoother" "fused joints") |" >> "$summary.tmp"
  add_observed_row "$dir/smoother" "$p" "Gaussian smoother" "fused joints"
  variance_flag="" variance_note=""
  if [[ -n "$variances" || -n "${FUSION_GRID:-}" ]]; then
    declare -A flags_of=() note_of=()
    : > "$dir/val_tuning.tsv"
    for v in ${variances:-model}; do
      for g in ${FUSION_GRID:-model}; do
        flags="" note="" tag="v${v}_f${g//:/-}"
        if [[ "$v" != model ]]; then flags="--decoder_variance_cm2 $v"; note="sigma_x^2 $v cm^2"; fi
        if [[ "$g" != model ]]; then
          IFS=: read -r g_obs g_dec g_sharp g_light <<< "$g"
          flags="$flags --fusion_observation_sigma_frames $g_obs --fusion_decoder_sigma_frames $g_dec"
          note="${note:+$note, }fusion widths $g_obs/$g_dec frames"
          if [[ -n "$g_sharp" ]]; then
            flags="$flags --fusion_decoder_sharp_speed_m_s $g_sharp"
            note="$note, sharp speed $g_sharp m/s"
          fi
          if [[ -n "$g_light" ]]; then
            flags="$flags --fusion_decoder_sharp_sigma_frames $g_light"
            note="$note, sharp sigma $g_light frames"
          fi
        fi
        rm -rf "$dir/val_regression_$tag"
        # shellcheck disable=SC2086
        "$mdvae" denoise --model "$model" "$noisy/$p/val" -o "$dir/val_regression_$tag" $flags \
          ${DENOISE_FLAGS:-} > /dev/null
        # shellcheck disable=SC2086
        "$mdvae" evaluate --gt "$noisy/$p/val" --pred "$dir/val_regression_$tag" -o "$dir/val_regression_$tag" \
          $fast_flag > /dev/null
        m=$(mean_of "$dir/val_regression_$tag" mpjpe_mm)
        a=$(mean_of "$dir/val_regression_$tag" accel_err_m_s2)
        echo "evaluate-corpus: $p $note: val regression fused MPJPE $m mm, accel err $a m/s^2"
        flags_of[$tag]=$flags note_of[$tag]=$note
        printf '%s\t%s\t%s\n' "$tag" "$m" "$a" >> "$dir/val_tuning.tsv"
      done
    done
    limit_flag="" limit_note=""
    case "${TUNE_ACCEL_LIMIT:-}" in
      "") ;;
      smoother) limit_flag="--accel_limit $(mean_of "$dir/val_smooth_$best_sigma" accel_err_m_s2)" ;;
      *) limit_flag="--accel_limit $TUNE_ACCEL_LIMIT" ;;
    esac
    if [[ -n "$limit_flag" ]]; then limit_note=", val accel err at most ${limit_flag#--accel_limit } m/s^2"; fi
    # shellcheck disable=SC2086
    chosen=$(python3 "$(dirname "$0")/pick_tuned_setting.py" $limit_flag < "$dir/val_tuning.tsv")
    echo "evaluate-corpus: $p chose ${note_of[$chosen]}$limit_note"
    variance_flag="${flags_of[$chosen]}"
    variance_note=", ${note_of[$chosen]} tuned on val$limit_note"
  fi
  for entry in $modes; do
    mode=${entry%%:*} budget_flag="" name=$entry
    if [[ "$entry" == *:* ]]; then
      case "$mode" in
        optimize) budget_flag="--opt_iterations ${entry#*:}" ;;
        finetune-clip) budget_flag="--finetune_clip_iterations ${entry#*:}" ;;
        *) echo "evaluate-corpus: mode $mode takes no iteration budget" >&2; exit 1 ;;
      esac
      name="${mode}_${entry#*:}"
    fi
    rm -rf "${dir:?}/$name"
    start=$(date +%s.%N)
    # shellcheck disable=SC2086
    "$mdvae" denoise --model "$model" --mode "$mode" "$test_in" -o "$dir/$name" ${DENOISE_FLAGS:-} $variance_flag \
      $budget_flag > "$dir/$name.log"
    secs=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
    # shellcheck disable=SC2086
    "$mdvae" evaluate --gt "$test_in" --pred "$dir/$name" -o "$dir/$name" $fast_flag > /dev/null
    echo "| $p | $entry, exported motion (${secs} s wall$variance_note) | $(row_of "$dir/$name" "exported motion") |" >> "$summary.tmp"
    echo "| $p | $entry, fused joints | $(row_of "$dir/$name" "fused joints") |" >> "$summary.tmp"
    echo "| $p | $entry, decoded params | $(row_of "$dir/$name" "decoded params") |" >> "$summary.tmp"
    echo "| $p | $entry, decoded joints | $(row_of "$dir/$name" "decoded joints") |" >> "$summary.tmp"
    add_observed_row "$dir/$name" "$p" "$entry, exported motion" "exported motion"
    add_observed_row "$dir/$name" "$p" "$entry, fused joints" "fused joints"
    add_observed_row "$dir/$name" "$p" "$entry, decoded params" "decoded params"
    add_observed_row "$dir/$name" "$p" "$entry, decoded joints" "decoded joints"
    for label in "exported motion" "fused joints" "decoded params" "decoded joints"; do
      add_breakdowns "$dir/$name" "$p" "$entry, $label" "$label"
    done
  done
done
cat "$fast_summary.tmp" "$source_summary.tmp" >> "$summary.tmp"
rm -f "$fast_summary.tmp" "$source_summary.tmp"
mv "$summary.tmp" "$summary"
cat "$summary"
