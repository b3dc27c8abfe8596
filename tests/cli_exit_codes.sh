#!/bin/sh
# The command line's exit codes, as a script sees them: 0 done, 1 compare over its bound,
# 2 bad input or a failed write (with its reason on stderr: one line, or two from the option
# parser, which adds "Run with --help"). Usage: cli_exit_codes.sh ATMOLUT SCRATCH_DIR
tool=$1
dir=$2
mkdir -p "$dir"
fails=0
expect() {  # expect CODE DESCRIPTION COMMAND...
  code=$1
  what=$2
  shift 2
  "$@" >"$dir/out" 2>"$dir/err"
  got=$?
  if [ "$got" -ne "$code" ]; then
    echo "FAIL: $what: exit $got, expected $code"
    cat "$dir/err"
    fails=$((fails + 1))
  elif [ "$code" -eq 2 ] && { [ "$(wc -l <"$dir/err")" -lt 1 ] || [ "$(wc -l <"$dir/err")" -gt 2 ]; }; then
    echo "FAIL: $what: expected its reason on one or two lines of stderr"
    cat "$dir/err"
    fails=$((fails + 1))
  fi
}
rays="altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg
0,85,80,0"
# A write to a full device is an error, not a success.
if [ -w /dev/full ]; then
  expect 2 "query > /dev/full" sh -c "printf '%s\n' '$rays' | '$tool' query --method reference >/dev/full"
fi
expect 2 "render --sun-zenith-deg nan" "$tool" render --method reference --view sunset --size 4x3 --sun-zenith-deg nan --out "$dir/x.png"
expect 2 "render --size 0x0" "$tool" render --method reference --size 0x0 --out "$dir/x.png"
expect 2 "render into a missing folder" "$tool" render --method reference --size 4x3 --out "$dir/missing/x.png"
expect 2 "a Mie g just below 1" sh -c "echo '{\"preset\": \"earth\", \"mie\": {\"g\": 0.999999999}}' > '$dir/g.json' && '$tool' query --config '$dir/g.json' --method reference </dev/null"
# Numeric options out of range are refused, not wrapped round or tried.
expect 2 "query --threads -1" sh -c "printf '%s\n' '$rays' | '$tool' query --method seed --threads -1"
expect 2 "query --threads 1000000" sh -c "printf '%s\n' '$rays' | '$tool' query --method seed --threads 1000000"
expect 2 "query --seed -1" sh -c "printf '%s\n' '$rays' | '$tool' query --method seed --seed -1"
expect 2 "query --samples 0" sh -c "printf '%s\n' '$rays' | '$tool' query --method seed --samples 0"
expect 2 "bake --check-rays -5" "$tool" bake --out "$dir/set" --check-rays -5
expect 2 "render --threads 1000000" "$tool" render --method reference --size 4x3 --threads 1000000 --out "$dir/x.png"
# A FIFO where a configuration belongs is refused, not read (which would block).
rm -f "$dir/fifo.json"
if mkfifo "$dir/fifo.json" 2>/dev/null; then
  expect 2 "query --config FIFO" sh -c "'$tool' query --config '$dir/fifo.json' --method reference </dev/null"
fi
# bake checks its folder before it bakes (the script's timeout would catch a bake first).
: >"$dir/a-file"
expect 2 "bake into a file" "$tool" bake --out "$dir/a-file"
expect 2 "bake under a file" "$tool" bake --out "$dir/a-file/set"
# compare: 0 whatever the difference, 1 over --max-p99, 2 on bad input.
expect 0 "render a small reference" "$tool" render --method reference --view orbit-400km --size 8x6 --out "$dir/a.exr"
expect 0 "compare an image with itself" "$tool" compare "$dir/a.exr" "$dir/a.exr" --max-p99 0
expect 0 "render by seed" "$tool" render --method seed --samples 4,2 --view orbit-400km --size 8x6 --out "$dir/b.exr"
expect 1 "compare over --max-p99" "$tool" compare "$dir/a.exr" "$dir/b.exr" --max-p99 1e-6
expect 2 "compare a missing file" "$tool" compare "$dir/a.exr" "$dir/none.exr"
expect 2 "compare --max-p99 nan" "$tool" compare "$dir/a.exr" "$dir/a.exr" --max-p99 nan
[ "$fails" -eq 0 ] && echo "all exit codes as expected"
exit "$fails"
