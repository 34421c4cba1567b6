#!/usr/bin/env bash
# Tractus on an emulated Cortex-M4F, checked against the host.
#
#   examples/cortex-m4/run.sh
#
# Builds the firmware (thumbv7em-none-eabihf), runs it under QEMU's mps2-an386 with semihosting
# and `-icount shift=0` (SysTick then counts executed instructions), builds the same crate for
# the host and runs it, and compares what the two rendered. Prints the firmware's lines (per
# utterance: samples, digest, peak, instructions), its peak stack, then one summary line:
#
#   digest=<hex> host_digest=<hex> insns_per_sample=<n> flash_bytes=<n> ram_bytes=<n>
#
# (insns_per_sample of [aka]; flash = vector table, code, read-only data and the initial values
# of .data; ram = .data and .bss, the statics, without the stack). Exits 1 when the target and
# the host rendered different samples or a guard tripped, 2 when something could not be built
# or run. The build goes to $TRACTUS_M4_TARGET_DIR (default: target/ beside this script).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
cd "$here"
export CARGO_TARGET_DIR=${TRACTUS_M4_TARGET_DIR:-$here/target}
target=thumbv7em-none-eabihf
host=$(rustc -vV | sed -n 's/^host: //p')
elf=$CARGO_TARGET_DIR/$target/release/tractus-cortex-m4

fail() { echo "cortex-m4: $*" >&2; exit 2; }
command -v qemu-system-arm >/dev/null || fail "qemu-system-arm is not installed"
sysroot_size="$(rustc --print sysroot)/lib/rustlib/$host/bin/llvm-size"
if [ -x "$sysroot_size" ]; then size=$sysroot_size
elif command -v llvm-size >/dev/null; then size=llvm-size
else fail "no llvm-size: rustup component add llvm-tools"; fi

# The panic locations in the firmware name source paths: map the checkout and the registry to
# fixed names, so that flash_bytes does not depend on where the project is checked out (cargo
# adds these to the flags of .cargo/config.toml).
root=$(cd "$here/../.." && pwd)
export CARGO_TARGET_THUMBV7EM_NONE_EABIHF_RUSTFLAGS="--remap-path-prefix=$root=/tractus \
--remap-path-prefix=${CARGO_HOME:-$HOME/.cargo}=/cargo"
cargo build --release --quiet --target "$target" || fail "firmware build failed"
cargo build --release --quiet --target "$host" || fail "host build failed"

# A hard fault hangs QEMU: the timeout ends it.
set +e
fw=$(timeout 300 qemu-system-arm -cpu cortex-m4 -machine mps2-an386 -nographic \
  -semihosting-config enable=on,target=native -icount shift=0 -kernel "$elf")
fw_status=$?
hs=$("$CARGO_TARGET_DIR/$host/release/tractus-cortex-m4")
host_status=$?
set -e
printf '%s\n' "$fw" | grep -v '^digest='
[ "$fw_status" -eq 124 ] && fail "QEMU timed out"

field() { sed -n "s/.*\\b$1=\\([^ ]*\\).*/\\1/p"; }
digest=$(printf '%s\n' "$fw" | grep '^digest=' | field digest)
host_digest=$(printf '%s\n' "$hs" | grep '^digest=' | field digest)
insns=$(printf '%s\n' "$fw" | grep '^aka:' | field insns_per_sample)
read -r text data bss _ < <("$size" "$elf" | tail -n 1)
echo "digest=${digest:-none} host_digest=${host_digest:-none} insns_per_sample=${insns:-none} flash_bytes=$((text + data)) ram_bytes=$((data + bss))"

status=0
# Every utterance line must agree up to the counts only the firmware has.
strip() { grep -E '^[a-z]+: samples=' | sed 's/ instructions=.*//'; }
if [ "$(printf '%s\n' "$fw" | strip)" != "$(printf '%s\n' "$hs" | strip)" ] \
  || [ -z "$digest" ] || [ "$digest" != "$host_digest" ]; then
  echo "cortex-m4: the target and the host rendered different samples" >&2
  status=1
fi
if [ "$fw_status" -ne 0 ] || [ "$host_status" -ne 0 ]; then
  echo "cortex-m4: firmware exit $fw_status, host exit $host_status (a guard tripped or an error)" >&2
  status=1
fi
exit $status
