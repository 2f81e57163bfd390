# The params file graph inputs may name (params_file: params.yaml) in a fuzz target's working
# directory; tools/fuzz.sh and the ctest smoke copy it there.
rate_hz: 10
text: hello
