/* a stand-in: cffi knows the standard types */
