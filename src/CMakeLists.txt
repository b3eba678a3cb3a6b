# placeholder in render branch
