"""What people read: the console table, plan.md, plan.html and its figures."""
