"""Files: tables (``.npy``/``.npz``), images, exports for C and shaders, and safe writing of all of them."""
