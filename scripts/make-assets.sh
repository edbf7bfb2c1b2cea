#!/usr/bin/env bash
# make-assets.sh — regenerates assets/ (the default face faceplay opens with no arguments) from ICT-FaceKit,
# deterministically: tests/shared/assets_test.cpp runs it into a scratch folder and checks the committed files are
# byte for byte what it makes.
#
#   scripts/make-assets.sh [facepack] [ICT-FaceKit root] [output folder]
#   defaults: build/dev/app/facepack, build/dev/_data/ict/ict-facekit (CMake extracts ../shared's tarball there),
#             assets/
#
# What it makes (assets/README.md says more):
#   ict-face.glb   facepack import of FaceXModel: jaw fitted (LBS), no identity modes, sparse morph targets
#                  (KHR_mesh_quantization, normalized SHORT, for each target whose deltas round within 1e-4 cm =
#                  1 um; the others, and the positions, float),
#                  vertex colours from ICT's materials (a skin tone for its grey face and head, whiter sclera,
#                  brown irises with pupils painted on the front of the eyeball shells, which cover ICT's
#                  textured iris meshes; teeth, gums and eyelashes as ICT has them), the translucent eye overlays (M_EyeOcclusion, M_EyeBlend,
#                  M_LacrimalFluid) left out, a head skin (core/head_skin.h: root, head at the neck pivot, the jaw,
#                  eye_L / eye_R at the sphere fits of the sclera shells, which turn with their irises) so that Live
#                  Link head and eye rotations play, and the authored clip assets/src/default_clip.json
#   ict-face.hss   facepack compress, hss-banded (--banded all), τ = 1e-3
#   LICENSE-ICT-FaceKit.txt, CREDITS-ICT-FaceKit.md   ICT-FaceKit's licence (MIT) and credits, copied verbatim
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
facepack=${1:-$root/build/dev/app/facepack}
ict=${2:-$root/build/dev/_data/ict/ict-facekit}
out=${3:-$root/assets}
[[ -x $facepack ]] || { echo "make-assets.sh: $facepack: no facepack there (build it first)" >&2; exit 1; }
[[ -d $ict/FaceXModel ]] || { echo "make-assets.sh: $ict/FaceXModel: no ICT-FaceKit there" >&2; exit 1; }
mkdir -p "$out"
"$facepack" import "$ict/FaceXModel" -o "$out/ict-face.glb" -q --no-identity --sparse-targets \
  --quantize-targets 1e-4 \
  --drop-material M_EyeOcclusion --drop-material M_EyeBlend --drop-material M_LacrimalFluid \
  --material-color M_Face=0.78,0.58,0.48 --material-color M_BackHead=0.78,0.58,0.48 \
  --material-color M_ScleraLeft=0.88,0.88,0.86 --material-color M_ScleraRight=0.88,0.88,0.86 \
  --iris M_ScleraLeft=0.30,0.18,0.08 --iris M_ScleraRight=0.30,0.18,0.08 \
  --eye-left M_ScleraLeft,M_IrisLeft --eye-right M_ScleraRight,M_IrisRight \
  --clip "$root/assets/src/default_clip.json"
# One thread for the HSS build: its reductions then run in one order, whatever the machine's core count.
OMP_NUM_THREADS=1 "$facepack" compress "$out/ict-face.glb" -o "$out/ict-face.hss" -q --banded all -t 1e-3
cp "$ict/LICENSE" "$out/LICENSE-ICT-FaceKit.txt"
cp "$ict/CREDITS.md" "$out/CREDITS-ICT-FaceKit.md"
