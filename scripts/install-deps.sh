#!/usr/bin/env bash
# Install the Debian packages AngioFusion needs to build, test and run its demo.
# Idempotent: only missing packages are installed. Runs as root or through sudo.
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build git pkg-config
  # ParaView 5.11 with its bundled VTK, and what find_package(ParaView) needs on Debian
  paraview paraview-dev python3-paraview
  qtbase5-dev libqt5opengl5-dev qttools5-dev libqt5svg5-dev qtxmlpatterns5-dev-tools libxml2-dev libglew-dev
  libgl2ps-dev libhdf5-openmpi-dev libnetcdf-dev libgdal-dev libavcodec-dev libavformat-dev
  libswscale-dev libtheora-dev libtiff-dev libpng-dev libjpeg-dev liblz4-dev liblzma-dev
  libexpat1-dev libfreetype-dev libdouble-conversion-dev libutfcpp-dev libboost-dev
  libeigen3-dev python3-dev python3-mpi4py libopenmpi-dev libx11-dev libgl-dev zlib1g-dev
  # ITK 5.2 (with GDCM) for the medical readers
  libinsighttoolkit5-dev
  # the DICOM Archive source: DCMTK's network module (C-ECHO, C-FIND, C-GET) and libcurl (DICOMweb)
  libdcmtk-dev libcurl4-openssl-dev
  # tests
  libgtest-dev nlohmann-json3-dev python3-numpy python3-nibabel python3-pydicom
  # the parsers' fuzz harnesses (Testing/Fuzz): clang with libFuzzer's runtime
  # (libclang_rt.fuzzer-x86_64.a is in libclang-rt-14-dev) and llvm-symbolizer for the reports
  clang-14 libclang-rt-14-dev llvm-14
  # a real DICOM server for the archive tests (each test runs its own, as the current user, on
  # free ports; the package's system service is not used)
  orthanc orthanc-dicomweb
  # MPI runs of pvbatch and pvserver (the distributed tests), and image comparison in them
  openmpi-bin python3-pil
  # headless rendering
  xvfb xauth libgl1-mesa-dri
)
# `install-deps.sh --bench`: also what the benchmarks compare against (OpenCV's camera calibration,
# run in Debian's python3, and plastimatch's DRR; never a plugin dependency).
if [ "${1:-}" = "--bench" ]; then
  packages+=(python3-opencv plastimatch)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${#missing[@]} missing packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
