# conda / Binder environment with the same pins as requirements.txt plus pyproject.toml's
# [cluster] extra (Dask), so notebook 08 runs on a LocalCluster (a test keeps them equal).
name: bumplib
channels:
  - conda-forge
dependencies:
  - python>=3.11,<3.14
  - pip
  - numpy=2.3.5
  - scipy=1.16.3
  - sympy=1.14.0
  - pandas=2.3.3
  - matplotlib=3.10.8
  - openpyxl=3.1.5
  - et-xmlfile=2.0.0
  - jupyterlab=4.5.11
  - nbval=0.11.0
  - pytest=8.4.2
  - pytest-xdist=3.8.0
  - execnet=2.1.2
  - hypothesis=6.175.0
  - nbconvert=7.16.6
  - ipykernel=6.30.1
  - jupytext=1.19.8
  - ruff=0.17.7
  - ipywidgets=8.1.9
  - selenium=4.38.0
  - dask=2026.8.0
  - distributed=2026.8.0
  - pip:
      - -e .
