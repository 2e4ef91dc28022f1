"""``python -m bumplib.synthetic [out_dir]`` regenerates the synthetic recordings."""
import sys

from . import main

main(sys.argv[1:])
