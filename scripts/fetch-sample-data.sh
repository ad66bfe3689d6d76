#!/usr/bin/env bash
# Fetch the real sample volumes the tests and benchmarks use, from Debian packages, into data/:
#   data/invesalius/usr/share/doc/invesalius-examples/examples/Cranium.inv3   head CT (InVesalius)
#   data/mricron/usr/share/mricron/templates/ch2.nii.gz          Colin27 T1 MRI (NIfTI)
# Idempotent; nothing is installed system-wide.
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p data/debs
fetch() { # package, folder, a file that proves it is unpacked
  local package=$1 folder=$2 marker=$3
  if [ -e "data/$folder/$marker" ]; then return 0; fi
  (cd data/debs && { apt-get download "$package" 2>/dev/null || { apt-get update -q && apt-get download "$package"; }; })
  dpkg -x data/debs/"$package"_*.deb "data/$folder"
  test -e "data/$folder/$marker" || { echo "fetch-sample-data: $package lacks $marker" >&2; exit 1; }
}
fetch invesalius-examples invesalius usr/share/doc/invesalius-examples/examples/Cranium.inv3
fetch mricron-data mricron usr/share/mricron/templates/ch2.nii.gz
echo "fetch-sample-data: data/ holds the head CT and Colin27"
