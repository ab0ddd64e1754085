# How the golden images are captured: sourced by the golden test (tests/cli/run_cli_test.sh) and by
# scripts/bless.sh, so that a re-blessed image is exactly what the test compares with.
golden_capture_args=(--frames 3 --width 192 --height 108)
