#!/usr/bin/env bash
# Guards the per-ISA inline namespaces of include/sdfmarch/config.hpp: code
# that a CPU may reach without having an instruction set must not use it.
#
#   check_isa_leaks.sh [--require-wide] [--strict] <binary>...
#
# Disassembles each binary (objdump -d), splits it into functions at objdump's
# `<symbol>:` headers, demangles the names (c++filt) and gives each function
# the widest ISA its name allows:
#   avx512  name mentions isa_avx512, xsimd::avx512* or (sdfmarch::Isa)3
#   avx2    ... isa_avx2, xsimd::avx2, xsimd::fma3<...> or (sdfmarch::Isa)2
#   sse4    ... isa_sse4, xsimd::sse4_* / ssse3 / sse3 or (sdfmarch::Isa)1
#   base    anything else, and every static initialiser (_GLOBAL__sub_I_*),
#           which runs at load time on every CPU whatever its file is called.
# Each instruction needs an ISA:
#   avx512  zmm registers, xmm16-31/ymm16-31, mask registers %k0-7, {1toN}, {z},
#           {sae}, EVEX-only mnemonics (vpternlog*, vpermt2*, kmov*, vpandd, ...)
#   avx2    ymm registers, any VEX instruction (v*: AVX, AVX2, FMA, F16C), BMI1/2
#   sse4    SSE3, SSSE3, SSE4.1, SSE4.2 and POPCNT instructions
# An instruction that needs more than its function allows is a leak: the
# linker may have kept an ISA-specific copy of an inline function under a
# name that portable code also calls. AVX2 and AVX-512 leaks fail (exit 1).
# SSE3..SSE4.2 instructions in a base function only warn (they would fault
# only on CPUs older than SSE4.2, which run the scalar path), unless --strict.
# Exit status 2 on bad use.
# --require-wide: also fail unless some AVX-512 and some AVX2 function is found
# (proof that the binary holds ISA code and that the scan sees it).
set -euo pipefail

require_wide=0
strict=0
files=()
for a in "$@"; do
    case "$a" in
        --require-wide) require_wide=1 ;;
        --strict) strict=1 ;;
        -*) echo "unknown option: $a" >&2; exit 2 ;;
        *) files+=("$a") ;;
    esac
done
[ ${#files[@]} -gt 0 ] || { echo "usage: $0 [--require-wide] [--strict] <binary>..." >&2; exit 2; }
command -v objdump >/dev/null || { echo "objdump not found (Debian package binutils)" >&2; exit 2; }
command -v c++filt >/dev/null || { echo "c++filt not found (Debian package binutils)" >&2; exit 2; }

status=0
for f in "${files[@]}"; do
    [ -f "$f" ] || { echo "no such file: $f" >&2; exit 2; }
    echo "== $f"
    set +e
    objdump -d --no-show-raw-insn "$f" | c++filt | awk -v require_wide="$require_wide" -v strict="$strict" '
    function level_name(l) { return l == 3 ? "avx512" : l == 2 ? "avx2" : l == 1 ? "sse4" : "base" }
    function allowed(name) {
        if (name ~ /^_GLOBAL__/) return 0
        if (name ~ /isa_avx512|xsimd::avx512|\(sdfmarch::Isa\)3/) return 3
        if (name ~ /isa_avx2|xsimd::avx2|xsimd::fma3<|\(sdfmarch::Isa\)2/) return 2
        if (name ~ /isa_sse4|xsimd::sse4_|xsimd::ssse3|xsimd::sse3|\(sdfmarch::Isa\)1/) return 1
        return 0
    }
    function need(m, ops) {
        if (ops ~ /%zmm|%[xy]mm(1[6-9]|2[0-9]|3[01])([^0-9]|$)|%k[0-7]|\{1to[0-9]+\}|\{z\}|\{sae\}|-sae\}/) return 3
        if (m ~ /^k(mov|and|andn|or|xor|xnor|not|test|ortest|shiftl|shiftr|unpck|add)[bwdq]?/) return 3
        if (m ~ /^v(pternlog|permt2|permi2|fixupimm|range|getexp|getmant|rndscale|reduce|rcp14|rsqrt14|rcp28|rsqrt28|exp2|scalef|compress|expand|pcompress|pexpand|pconflict|plzcnt|pmadd52|dbpsadbw|blendm|pblendm|pbroadcastm|pmovm2|fpclass|pshufbitqmb|popcnt|pshld|pshrd|dpbusd|dpwssd|pmultishift|perm[bw]|sqrt14)/) return 3
        if (m ~ /^vpcmpu?[bwdq]$|^vpmov[bwdq]2m$|^vpmov(us|s)?[qdw][bwd]$|^vp(and|andn|or|xor)[dq]$|^vmovdq[au](8|16|32|64)$/) return 3
        if (m ~ /^v(extract|insert)[fi](32x4|64x2|32x8|64x4)$|^vshuf[fi](32x4|64x2)$|^vbroadcast[fi](32x2|32x4|32x8|64x2|64x4)$/) return 3
        if (m ~ /^vp(abs|maxs|maxu|mins|minu)q$|^vpmullq$|^vpsra(v)?q$|^vpro[lr]v?[dq]$|^vcvt.*(2u|u2|qq)/) return 3
        if (ops ~ /%ymm/) return 2
        if (m ~ /^v/ && m !~ /^(verr|verw|vm[a-z]*)$/) return 2
        if (m ~ /^(andn|bextr|blsi|blsr|blsmsk|bzhi|pdep|pext|rorx|sarx|shlx|shrx|mulx)[lq]?$/) return 2
        if (m ~ /^(pblendvb|blendvp[sd]|blendp[sd]|pblendw|roundp[sd]|rounds[sd]|dpp[sd]|insertps|extractps|pextr[bdq]|pinsr[bdq]|pmaxs[bd]|pmaxu[wd]|pmins[bd]|pminu[wd]|pmulld|pmuldq|ptest|pcmpeqq|pcmpgtq|packusdw|mpsadbw|phminposuw|movntdqa)$/) return 1
        if (m ~ /^(pmov[sz]x[bwd][wdq]|pcmp[ei]str[im]|crc32[bwlq]?|popcnt[wlq]?|pshufb|palignr|ph(add|sub)(w|d|sw)|pabs[bwd]|pmulhrsw|pmaddubsw|psign[bwd]|addsubp[sd]|movs[hl]dup|movddup|lddqu|h(add|sub)p[sd])$/) return 1
        return 0
    }
    # One report per function: the widest instruction it needs beyond its name, the first such.
    function flush() {
        if (worst > allow && (worst >= 2 || strict)) {
            ++leaks
            printf("LEAK: %s instruction in a function allowed only %s: %s\n      first: %s\n",
                   level_name(worst), level_name(allow), name, first)
        } else if (worst > allow) {
            ++warnings
            printf("WARN: %s instruction in a function allowed only %s: %s\n      first: %s\n",
                   level_name(worst), level_name(allow), name, first)
        }
        worst = 0
    }
    /^[0-9a-f]+ <.*>:$/ {
        flush()
        name = substr($0, index($0, "<") + 1)
        name = substr(name, 1, length(name) - 2)
        ++functions
        allow = allowed(name)
        ++byclass[allow]
        next
    }
    /^ +[0-9a-f]+:\t/ {
        n = split($0, f, "\t")
        if (n < 2) next
        k = split(f[2], tok, " ")
        i = 1
        while (i <= k && tok[i] ~ /^(lock|rep|repz|repnz|repe|repne|notrack|bnd|data16|addr32|cs|ds|ss|es|fs|gs|rex(\.[WRXB]+)?|\{[a-z0-9]+\})$/) {
            if (tok[i] == "{evex}") evex = 1
            ++i
        }
        if (i > k) next
        m = tok[i]
        ops = ""
        for (j = i + 1; j <= k; ++j) ops = ops " " tok[j]
        l = need(m, ops)
        if (evex && l < 3) l = 3
        evex = 0
        if (l == 3) wide3[allow] = 1
        if (l == 2) wide2[allow] = 1
        if (l > allow && l > worst) {
            worst = l
            first = m ops
        }
        ++instructions
    }
    END {
        flush()
        printf("   %d functions (%d base, %d sse4, %d avx2, %d avx512 by name), %d instructions\n",
               functions, byclass[0], byclass[1], byclass[2], byclass[3], instructions)
        if (functions < 10) { print "FAIL: too few symbols: is the binary stripped?"; exit 1 }
        if (require_wide && !(3 in wide3)) { print "FAIL: no AVX-512 function uses AVX-512 instructions: is the scan blind?"; exit 1 }
        if (require_wide && !(2 in wide2)) { print "FAIL: no AVX2 function uses AVX2 instructions: is the scan blind?"; exit 1 }
        if (leaks) { printf("FAIL: %d leak(s)\n", leaks); exit 1 }
        print "   no ISA leaks" (warnings ? sprintf(" (%d sse4 warning(s), see above)", warnings) : "")
    }'
    rc=${PIPESTATUS[2]}
    set -e
    [ "$rc" -eq 0 ] || status=1
done
exit $status
