"""Rebuild this folder's subset of the NASA NESC check-case data from the published set.

Usage: python test/data/nesc/extract.py NESC_DATA_DIR [CONSENSUS_SPREAD_TXT]

NESC_DATA_DIR is the ``NESC_data`` folder of the public nasa/simupy-flight repository (the
NESC Academy's ``Atmospheric_checkcases.zip`` and model packages, see README.md here). The
CSVs are cut to the columns the tests read; every kept cell is the source's text, unchanged.
The DAVE-ML files are copied whole. ``consensus_spread.txt`` is not part of the NASA release
(a file derived from the CSVs when the set was assembled, see README.md); given its path, the
blocks of cases 2, 3 and 4 are kept, otherwise the committed one stays.
"""

from __future__ import annotations

import csv
import shutil
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

EULER = [f'eulerAngle_deg_{a}' for a in ('Roll', 'Pitch', 'Yaw')]
RATES = [f'bodyAngularRateWrtEi_deg_s_{a}' for a in ('Roll', 'Pitch', 'Yaw')]
BRICK = ['time', 'altitudeMsl_ft', 'feVelocity_ft_s_Z', 'latitude_deg', 'longitude_deg',
         *EULER, *RATES]
SPHERE = ['time', 'altitudeMsl_ft', 'feVelocity_ft_s_Z', 'mach', 'dynamicPressure_lbf_ft2',
          'airDensity_slug_ft3', *EULER, *RATES]

# the signals of case 4 that consensus_spread.txt omits; the tests compute their spread
SPHERE_SPREAD = ['time', 'mach', 'dynamicPressure_lbf_ft2']
CASE_DIRS = {2: 'Atmos_02_TumblingBrickNoDamping', 3: 'Atmos_03_TumblingBrickDamping',
             4: 'Atmos_04_DroppedSphereRoundNonRotation'}

# (case, tool, the columns kept)
CSVS: list[tuple[int, str, list[str]]] = [
    (2, '05', BRICK), (3, '05', BRICK), (4, '05', SPHERE),
    (4, '04', SPHERE_SPREAD), (4, '06', SPHERE_SPREAD)]

DAVEML = ['All_models/F16_package/F16_S119_source/F16_aero.dml',
          'All_models/F16_package/F16_S119_source/F16_prop.dml']


def cut_columns(source: Path, target: Path, columns: list[str]) -> None:
    """Write the named columns of source (the first of a repeated name) to target."""
    with source.open(newline='') as f:
        rows = list(csv.reader(f))
    header = rows[0]
    index = [header.index(name) for name in columns]
    target.parent.mkdir(parents=True, exist_ok=True)
    with target.open('w', newline='') as f:
        out = csv.writer(f, lineterminator='\n')
        for row in rows:
            out.writerow([row[k] for k in index])


def keep_consensus_blocks(source: Path, target: Path) -> None:
    """Write the ``== <case directory>`` blocks of the cases above, lines unchanged."""
    kept: list[str] = []
    keep = False
    for line in source.read_text().splitlines(keepends=True):
        if line.startswith('=='):
            keep = line.split()[1] in CASE_DIRS.values()
        if keep:
            kept.append(line)
    target.write_text(''.join(kept))


def main(argv: list[str]) -> int:
    """Copy the subset from the source folder named in argv."""
    if len(argv) not in (1, 2):
        sys.exit('usage: python test/data/nesc/extract.py NESC_DATA_DIR [CONSENSUS_SPREAD_TXT]')
    source = Path(argv[0])
    for case, sim, columns in CSVS:
        rel = Path('Atmospheric_checkcases') / CASE_DIRS[case] / f'Atmos_0{case}_sim_{sim}.csv'
        cut_columns(source / rel, HERE / rel, columns)
    if len(argv) == 2:
        keep_consensus_blocks(Path(argv[1]), HERE / 'consensus_spread.txt')
    for rel_name in DAVEML:
        (HERE / rel_name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(source / rel_name, HERE / rel_name)
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
