# odamot-minifv-train (./odamot minifv-train): the offline PCA + Gaussian of
# the mini Fisher Vector, from source-domain images.
odamot_add_app(odamot-minifv-train SOURCES main.cpp LIBS odamot::features opencv_imgcodecs)
