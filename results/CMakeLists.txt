# The HDF5 results store: every byte of the store file is written here.
