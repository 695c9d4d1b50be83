# conda env create -f environment.yml && conda activate spsm
# conda-forge for the scientific stack, CPU torch, then spsm itself in editable mode.
name: spsm
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pytorch=2.13.0=*cpu*
  - numpy>=1.26
  - scipy>=1.11
  - trimesh>=4.0
  - matplotlib>=3.8
  - ipywidgets>=8.1
  - pythreejs>=2.4
  - scikit-learn>=1.4
  - tqdm>=4.66
  - pybullet>=3.2
  # test extra
  - pytest>=8
  - hypothesis>=6
  - nbval>=0.11
  - jupyterlab>=4
  - nbstripout>=0.7
  - setuptools>=77
  - playwright-python>=1.44    # PyPI's playwright; the browser test also needs a system chromium on PATH
  - pip:
      - -e .[test]
