# conda env create -f environment.yml && conda activate spsm   (run from the repository's root)
# conda gives Python and the CPU build of torch; pip then installs everything else at the tested versions of
# constraints.txt (the same lock as the README's commands and CI) and spsm itself in editable mode.
name: spsm
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pytorch=2.13.0=*cpu*        # the lock's torch==2.13.0
  - pip:
      - -c constraints.txt
      - -e .[test]
