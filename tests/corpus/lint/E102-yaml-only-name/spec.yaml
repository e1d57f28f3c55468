name: lonely
